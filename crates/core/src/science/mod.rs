//! Layer 4, the science: the environment contract with its planner-visible roles and
//! OSSE generators ([`environment`]), the sealed hidden reference ([`mod@reference`]), the
//! observation operator that samples it along executed trajectories ([`observe`]) and
//! the evaluator that scores reconstructions against it ([`evaluate`]).
//!
//! The reference's values are readable only inside this layer: its sampler is
//! `pub(in crate::science)`. Planners live in [`crate::planning`], above it, and see the
//! other roles through [`crate::planning::planners::PlannerView`], which has no path to
//! the reference at all.

pub mod environment;
pub mod evaluate;
pub mod observe;
pub mod prior_error;
pub mod reference;
