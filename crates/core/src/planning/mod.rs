//! Layer 5, planning: the flat-array A* on the mission grid ([`astar`]) and its queue
//! ([`open_set`]), task
//! decomposition into segments and the reachable region ([`segments`]), the planners with
//! the view they receive ([`planners`]), that view as a file for outside planners
//! ([`sealed`]), the protocol they are spoken to in ([`protocol`]), and what closed-loop
//! planners are told at each surfacing ([`replan`]). Nothing here can
//! reach the hidden reference: [`crate::science::reference`] seals it below this layer.

pub mod astar;
pub mod open_set;
pub mod planners;
pub mod protocol;
pub mod replan;
pub mod sealed;
pub mod segments;

/// Water shallower than a dive's minimum altitude plus this (m) cannot be planned
/// through, by the planners or the reachable region: the glider could not dive there.
pub const MIN_PLAN_WATER_M: f64 = 5.0;
