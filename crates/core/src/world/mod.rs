//! Layer 2, the physical world a glider flies through: the mission depth grid and its
//! operational masks ([`bathymetry`]) and the currents, analytic or gridded
//! ([`currents`]). Depends on [`crate::foundation`] only.

pub mod bathymetry;
pub mod currents;
