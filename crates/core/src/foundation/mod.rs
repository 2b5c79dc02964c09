//! Layer 1, foundation: what every other layer builds on and which knows nothing of
//! gliders. Geodesy and frames ([`geo`]), axes, grids and 4D fields with their support
//! policies ([`grid`]), canonical JSON and SHA-256 ([`canonical`]), provenance records
//! ([`provenance`]), the seeded random streams ([`rng`]), the error a name outside its
//! list gets ([`names`]) and the path to where a JSON parse error lies ([`json_path`]).

pub mod canonical;
pub mod geo;
pub mod grid;
pub mod json_path;
pub mod names;
pub mod provenance;
pub mod rng;
