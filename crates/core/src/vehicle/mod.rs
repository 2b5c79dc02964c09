//! Layer 3, the vehicle and what it is told: the mission contract (clock, fleet,
//! vehicle, dive policy, sensor schedule, preflight) ([`mission`]), waypoint plans
//! ([`plan`]), the plan-versus-track measure ([`deviation`]), the Slocum flight model ([`flight`]) and the engine that flies plans
//! through the world ([`engine`]). Depends on [`crate::foundation`] and [`crate::world`].

pub mod deviation;
pub mod engine;
pub mod flight;
pub mod mission;
pub mod plan;
