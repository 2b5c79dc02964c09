//! Layer 6, the pipeline that ties the layers into experiments: episode packs and their
//! preflight and planner view ([`episode`]), the plan-to-observation run ([`run`]), its closed loop ([`closed_loop`]) and each distinct flight of a batch flown once ([`flights`]), the
//! artifacts and fingerprint of a result ([`artifact`]), the experiment a user builds tab
//! by tab ([`experiment`]), the builders of the frozen episodes ([`frozen`]), their seeded families ([`families`]) and
//! the paper's saturated regime ([`saturated`]), the
//! controlled benchmark ([`benchmark`]) with its statistics ([`stats`], [`comparison`]).

pub mod artifact;
pub mod benchmark;
pub mod closed_loop;
pub mod comparison;
pub mod episode;
pub mod experiment;
pub mod families;
pub mod field_audit;
pub mod flights;
pub mod frozen;
pub mod run;
pub mod saturated;
pub mod stats;
