//! # glider_core
//!
//! The pure, deterministic science core of glider-range: domain and geodesy, bathymetry
//! and masks, currents, the environment contract, plans and planners, the mission spec,
//! the kinematic engine, the Slocum flight model, the observation operator, the evaluator
//! and the artifacts.
//!
//! ## Conventions
//!
//! * **Frame.** Positions are geodetic WGS84 [`geo::LonLat`] in radians inside the core;
//!   degrees (`lon_deg`, `lat_deg`) appear only in I/O types (specs, records, files).
//!   Velocities are (u east, v north) in m/s. The local metric frame is east/north in
//!   metres ([`geo::LocalFrame`], [`geo::metres_per_rad`]).
//! * **Heading** is measured clockwise from true north: 0 = north, π/2 = east.
//! * **Depth** is positive down from the sea surface, in metres; seabed depth is positive
//!   in water and negative on land.
//! * **Time** is seconds since the mission epoch (`clock.start_utc`), `t_s`.
//! * **Units in names**: `depth_m`, `speed_mps`, `dt_s`, `heading_rad`, `turn_rate_deg_s`.
//!
//! ## Determinism contract
//!
//! The same inputs and seed give bit-identical artifacts natively and in wasm:
//! transcendental functions go through `libm` (never `std`'s platform maths), every
//! random choice comes from a seeded ChaCha stream ([`rng`]), nothing iterates a hash
//! map, and JSON is written canonically ([`canonical`]). The core does no I/O, reads no
//! clock, spawns no threads and links no platform crate.
//!
//! ## Information boundary
//!
//! Planners receive a [`planners::PlannerView`], which holds the permitted roles only.
//! The hidden reference lives in [`truth::ReferenceField`], readable only inside
//! [`truth`] by the observation operator and the evaluator.
//!
//! ```
//! use glider_core::{episode::Episode, experiment::{run_planner, RunOptions}, planners};
//! # let json = include_str!("../../../episodes/csf/episode.json");
//! let episode = Episode::from_json(json).unwrap();
//! let result = run_planner(&episode, planners::by_id("direct").unwrap().as_ref(), 1, RunOptions::default()).unwrap();
//! assert_eq!(result.metrics.operational.states, 121);
//! assert!(result.fingerprint.starts_with("sha256:"));
//! ```

pub mod artifact;
pub mod bathymetry;
pub mod benchmark;
pub mod build;
pub mod canonical;
pub mod currents;
pub mod design;
pub mod engine;
pub mod environment;
pub mod episode;
pub mod experiment;
pub mod flight;
pub mod geo;
pub mod grid;
pub mod mission;
pub mod plan;
pub mod planners;
pub mod provenance;
pub mod rng;
pub mod segments;
pub mod truth;

pub use truth::{evaluate, observe};
