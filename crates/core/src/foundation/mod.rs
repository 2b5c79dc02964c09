//! Layer 1, foundation: what every other layer builds on and which knows nothing of
//! gliders. Geodesy and frames ([`geo`]), axes, grids and 4D fields with their support
//! policies ([`grid`]), canonical JSON and SHA-256 ([`canonical`]), provenance records
//! ([`provenance`]), the seeded random streams ([`rng`]) and the error a name outside its
//! list gets ([`names`]).

pub mod canonical;
pub mod geo;
pub mod grid;
pub mod names;
pub mod provenance;
pub mod rng;
