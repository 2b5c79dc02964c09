//! # glider_core
//!
//! The pure, deterministic science core of glider-range: domain and geodesy, bathymetry
//! and masks, currents, the environment contract, plans and planners, the mission spec,
//! the kinematic engine, the Slocum flight model, the observation operator, the evaluator
//! and the artifacts.
//!
//! ## Conventions
//!
//! * **Frame.** Positions are geodetic WGS84 [`foundation::geo::LonLat`] in radians inside the core;
//!   degrees (`lon_deg`, `lat_deg`) appear only in I/O types (specs, records, files).
//!   Velocities are (u east, v north) in m/s. The local metric frame is east/north in
//!   metres ([`foundation::geo::LocalFrame`], [`foundation::geo::metres_per_rad`]).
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
//! random choice comes from a seeded ChaCha stream ([`foundation::rng`]), nothing iterates a hash
//! map, and JSON is written canonically ([`foundation::canonical`]). The core does no I/O, reads no
//! clock, spawns no threads and links no platform crate.
//!
//! ## Information boundary
//!
//! Planners receive a [`planning::planners::PlannerView`], which holds the permitted roles
//! only. The hidden reference lives in [`science::reference::ReferenceField`], readable
//! only inside [`science`], by the observation operator and the evaluator.
//!
//! ## Layers
//!
//! The modules are grouped in six layers; each uses only the layers before it, and no
//! two modules of a layer use each other both ways (`scripts/check-cycles.py`):
//!
//! 1. [`foundation`]: geodesy, grids and fields, canonical JSON, provenance, seeded streams;
//! 2. [`world`]: bathymetry and masks, currents;
//! 3. [`vehicle`]: the mission contract, plans, the Slocum flight model, the engine;
//! 4. [`science`]: the environment and its OSSE generators, the sealed reference, the
//!    observation operator, the evaluator;
//! 5. [`planning`]: A* on the mission grid, segments, the planners and their view;
//! 6. [`pipeline`]: episodes, the plan-to-observation run, artifacts, experiment specs,
//!    the frozen episodes and the benchmark.
//!
//! ```
//! use glider_core::pipeline::{episode::Episode, run::{run_planner, RunOptions}};
//! use glider_core::planning::planners;
//! # let json = include_str!("../../../episodes/csf/episode.json");
//! let episode = Episode::from_json(json).unwrap();
//! let result = run_planner(&episode, planners::by_id("direct").unwrap().as_ref(), 1, RunOptions::default()).unwrap();
//! assert_eq!(result.metrics.operational.states, 121);
//! assert!(result.fingerprint.starts_with("sha256:"));
//! ```

pub mod foundation;
pub mod pipeline;
pub mod planning;
pub mod science;
pub mod vehicle;
pub mod world;
