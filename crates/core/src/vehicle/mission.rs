//! The mission specification: clock, fleet (deployment, recovery, vehicle limits and dive
//! policy per glider), waypoint defaults and the observation schedule, with validation
//! that names the offending field.
//!
//! The reference mission of the design paper is a 60 h horizon at 0.42 m/s through-water
//! speed with a 30 min output step (121 states); the engine integrates with a finer step.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use crate::foundation::geo::{GeoError, GeoPoint, LonLat, rad_from_deg};
use crate::foundation::names::UnknownName;
use crate::vehicle::flight::vehicle::{FlightTier, FlightVehicle};

/// Errors in a mission specification. Each names the field at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MissionError {
    /// A number is NaN, infinite, or outside its allowed range.
    #[error("mission field `{field}` = {}: {reason}", given(*.value))]
    BadValue {
        /// Dotted path of the field, e.g. `fleet[0].vehicle.speed_mps`.
        field: String,
        /// The value given.
        value: f64,
        /// What it must be (the ceilings' reasons are formatted from [`ceilings`]).
        reason: Cow<'static, str>,
    },
    /// A coordinate is invalid.
    #[error("mission field `{field}`: {source}")]
    BadPoint {
        /// Dotted path of the field.
        field: String,
        /// Why.
        source: GeoError,
    },
    /// The fleet has no gliders.
    #[error("mission field `fleet` is empty: a mission needs at least one glider")]
    EmptyFleet,
    /// More gliders than [`ceilings::FLEET`].
    #[error(
        "mission field `fleet` has {0} gliders, more than {max}: beyond any coordinated deployment, and each costs the evaluator megabytes",
        max = ceilings::FLEET
    )]
    FleetTooLarge(usize),
    /// Two gliders share an id.
    #[error("mission field `fleet`: glider id `{0}` is used twice")]
    DuplicateGlider(String),
    /// The start time is not an RFC 3339 UTC timestamp.
    #[error("mission field `clock.start_utc` = `{0}` is not an RFC 3339 timestamp such as 2024-06-01T00:00:00Z")]
    BadStart(String),
    /// A time step does not divide another.
    #[error("mission field `{field}` = {value} s must be a whole multiple of clock.integration_dt_s = {dt_s} s")]
    NotAMultiple {
        /// Dotted path of the field.
        field: String,
        /// The value given.
        value: f64,
        /// The integration step.
        dt_s: f64,
    },
}

/// The mission clock.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Clock {
    /// Mission epoch (RFC 3339, UTC). All times are seconds since this instant.
    pub start_utc: String,
    /// Mission horizon (s).
    pub horizon_s: f64,
    /// Spacing of the reported trajectory states (s).
    pub output_dt_s: f64,
    /// Internal integration step (s); divides `output_dt_s`.
    pub integration_dt_s: f64,
}

/// Vehicle limits, constant through the mission. Without `flight` (or with its tier
/// `kinematic`) the engine flies `speed_mps` and the dive policy's rates; with a flight
/// tier the speeds come from the flight model ([`crate::vehicle::flight::vehicle`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Horizontal through-water speed while gliding (m/s; the kinematic tier).
    pub speed_mps: f64,
    /// Largest heading change rate (degrees per second).
    pub max_turn_rate_deg_s: f64,
    /// Largest vertical speed the vehicle can hold (m/s; the kinematic tier).
    pub max_vertical_speed_mps: f64,
    /// The flight-model vehicle, for the steady- and dynamic-flight tiers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<FlightVehicle>,
}

impl Vehicle {
    /// The reference vehicle: 0.42 m/s, 1 °/s turns, 0.3 m/s vertical.
    pub const fn reference() -> Self {
        Self {
            speed_mps: 0.42,
            max_turn_rate_deg_s: 1.0,
            max_vertical_speed_mps: 0.3,
            flight: None,
        }
    }
}

/// Named dive policies; all surface every 2 h for 5 min.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DivePreset {
    /// 100 m turnaround.
    Fixed,
    /// 40 m turnaround.
    Shallow,
    /// 200 m turnaround.
    Deep,
}

impl DivePreset {
    /// Every preset, in the order lists show them.
    pub const ALL: [Self; 3] = [Self::Fixed, Self::Shallow, Self::Deep];

    /// The preset's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fixed => "fixed",
            Self::Shallow => "shallow",
            Self::Deep => "deep",
        }
    }
}

impl core::str::FromStr for DivePreset {
    type Err = UnknownName;

    /// `fixed`, `shallow` or `deep`.
    ///
    /// ```
    /// use glider_core::vehicle::mission::DivePreset;
    /// assert_eq!("deep".parse::<DivePreset>(), Ok(DivePreset::Deep));
    /// assert!("abyssal".parse::<DivePreset>().unwrap_err().to_string().contains("fixed, shallow or deep"));
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| UnknownName::new("dive policy", s, Self::ALL.map(Self::name)))
    }
}

/// A sawtooth dive policy: dive to the turnaround depth (the target, or less where the
/// seabed minus the minimum altitude is shallower), climb, and repeat. At the top of the
/// first climb after `surface_interval_s` submerged, the glider surfaces for
/// `surface_duration_s` (GPS fix and communications), drifting with the surface current.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct DivePolicy {
    /// Preset name, or `custom`.
    pub name: String,
    /// Turnaround depth in deep water (m).
    pub target_depth_m: f64,
    /// Minimum altitude above the seabed (m): the clearance rule.
    pub min_altitude_m: f64,
    /// Time submerged between surfacings (s).
    pub surface_interval_s: f64,
    /// Time spent at the surface each surfacing (s).
    pub surface_duration_s: f64,
    /// Descent rate (m/s).
    pub dive_rate_mps: f64,
    /// Ascent rate (m/s).
    pub climb_rate_mps: f64,
}

impl DivePolicy {
    /// A preset policy.
    ///
    /// ```
    /// use glider_core::vehicle::mission::{DivePolicy, DivePreset};
    /// let deep = DivePolicy::preset(DivePreset::Deep);
    /// assert_eq!(deep.target_depth_m, 200.0);
    /// ```
    pub fn preset(p: DivePreset) -> Self {
        let target_depth_m = match p {
            DivePreset::Fixed => 100.0,
            DivePreset::Shallow => 40.0,
            DivePreset::Deep => 200.0,
        };
        Self {
            name: p.name().to_owned(),
            target_depth_m,
            min_altitude_m: 5.0,
            surface_interval_s: 7200.0,
            surface_duration_s: 300.0,
            dive_rate_mps: 0.15,
            climb_rate_mps: 0.15,
        }
    }
}

/// One glider of the fleet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct GliderSpec {
    /// Unique id used in plans and artifacts.
    pub id: String,
    /// Where the glider enters the water at t = 0.
    pub deployment: GeoPoint,
    /// Where it is picked up.
    pub recovery: GeoPoint,
    /// Recovery happens at the surface within this distance of `recovery` (m).
    pub recovery_radius_m: f64,
    /// Vehicle limits.
    pub vehicle: Vehicle,
    /// Dive policy.
    pub dive: DivePolicy,
}

/// Acceptance radius and dwell used for waypoints that do not set their own.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct WaypointDefaults {
    /// A waypoint is reached within this horizontal distance (m).
    pub acceptance_radius_m: f64,
    /// Time to loiter at a reached waypoint before heading on (s).
    pub dwell_s: f64,
}

/// The sampling schedule of the science sensor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ObservationSchedule {
    /// Variable sampled (must match the environment's variable).
    pub variable: String,
    /// Time between samples (s); a whole multiple of the integration step.
    pub interval_s: f64,
    /// The sensor samples only below this depth (m); shallower samples fail QC.
    pub min_depth_m: f64,
    /// Standard deviation of additive Gaussian noise (variable units); 0 for noiseless.
    pub noise_std: f64,
    /// Seed of the noise stream.
    pub noise_seed: u64,
}

/// A complete, reproducible mission specification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct MissionSpec {
    /// Clock.
    pub clock: Clock,
    /// Gliders.
    pub fleet: Vec<GliderSpec>,
    /// Waypoint defaults.
    pub waypoints: WaypointDefaults,
    /// Observation schedule.
    pub observation: ObservationSchedule,
}

/// A value as a refusal quotes it: as typed for everyday sizes, in exponent form past them
/// (`1e308`, not 309 digits).
pub(crate) fn given(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && value != 0.0 && !(1e-6..1e15).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

fn bad(field: impl Into<String>, value: f64, reason: impl Into<Cow<'static, str>>) -> MissionError {
    MissionError::BadValue {
        field: field.into(),
        value,
        reason: reason.into(),
    }
}

fn positive(field: impl Into<String>, value: f64) -> Result<(), MissionError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(bad(field, value, "must be a positive, finite number"))
    }
}

fn non_negative(field: impl Into<String>, value: f64) -> Result<(), MissionError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(bad(field, value, "must be a finite number ≥ 0"))
    }
}

/// A dive shallower than this (m) is not worth starting: where the seabed leaves less room
/// the glider is stranded, and a dive policy aiming shallower is refused.
pub const MIN_DIVE_DEPTH_M: f64 = 2.0;

/// A Julian year (s), the unit the horizon's ceiling is said in.
const YEAR_S: f64 = 365.25 * 86_400.0;

/// Ceilings that catch a slipped decimal point (4.2 m/s for 0.42) or a run too large to hold
/// before it flies: each is well beyond any glider or deployment, so no real one is refused.
pub mod ceilings {
    /// Through-water speed (m/s): buoyancy gliders fly 0.2–0.5 m/s, thruster-assisted about 1.
    pub const SPEED_MPS: f64 = 2.0;
    /// Vertical speed (m/s): gliders dive and climb at 0.1–0.3 m/s.
    pub const VERTICAL_SPEED_MPS: f64 = 2.0;
    /// Heading change rate (°/s): gliders turn at a few degrees a second.
    pub const TURN_RATE_DEG_S: f64 = 90.0;
    /// Waypoint acceptance radius (m): pilots use 100 m to a few km; past 100 km a waypoint
    /// counts as reached from across the mission, so every one is reached at the start.
    pub const ACCEPTANCE_RADIUS_M: f64 = 100_000.0;
    /// Dive depth (m): the deepest ocean.
    pub const DEPTH_M: f64 = 11_000.0;
    /// Horizon (s): two years, twice a long glider deployment.
    pub const HORIZON_S: f64 = 2.0 * super::YEAR_S;
    /// Gliders in one fleet.
    pub const FLEET: usize = 100;
    /// Integration steps, summed over the fleet (time, not memory).
    pub const STEPS: f64 = 5e7;
    /// Reported states, and observations, summed over the fleet: a few hundred bytes each
    /// while a run is held, so a browser tab stays well within its memory.
    pub const REPORTED: f64 = 1e6;
}

/// Why an acceptance radius over [`ceilings::ACCEPTANCE_RADIUS_M`] is refused.
pub(crate) fn radius_too_large() -> String {
    format!(
        "is over {} km: the waypoint would count as reached from across the mission",
        ceilings::ACCEPTANCE_RADIUS_M / 1000.0
    )
}

/// `value ≤ max`, else `reason` (made only then: it formats the ceiling into its words).
fn at_most(
    field: impl Into<String>,
    value: f64,
    max: f64,
    reason: impl FnOnce() -> String,
) -> Result<(), MissionError> {
    if value <= max {
        Ok(())
    } else {
        Err(bad(field, value, reason()))
    }
}

fn multiple_of(field: &str, value: f64, dt_s: f64) -> Result<(), MissionError> {
    let k = (value / dt_s).round();
    if k >= 1.0 && (k * dt_s - value).abs() <= 1e-9 * value.abs().max(1.0) {
        Ok(())
    } else {
        Err(MissionError::NotAMultiple {
            field: field.to_owned(),
            value,
            dt_s,
        })
    }
}

/// Parses an RFC 3339 instant and returns it as Unix seconds.
pub fn parse_utc(s: &str) -> Option<i64> {
    time::OffsetDateTime::parse(s, &time::format_description::well_known::Rfc3339)
        .ok()
        .map(|t| t.unix_timestamp())
}

/// Formats mission time as an RFC 3339 UTC timestamp with millisecond precision.
pub fn format_utc(epoch_unix_s: i64, t_s: f64) -> String {
    let whole = t_s.floor();
    let ms = ((t_s - whole) * 1000.0).round() as i64;
    let total_ms = (epoch_unix_s + whole as i64) * 1000 + ms;
    let t = time::OffsetDateTime::from_unix_timestamp_nanos(i128::from(total_ms) * 1_000_000)
        .unwrap_or(time::OffsetDateTime::UNIX_EPOCH);
    let fmt = time::macros::format_description!("[year]-[month]-[day]T[hour]:[minute]:[second].[subsecond digits:3]Z");
    t.format(&fmt).unwrap_or_default()
}

impl MissionSpec {
    /// The reference mission of the design paper: one glider `g1`, a 60 h horizon from
    /// 2024-06-01T00:00Z, the reference vehicle (0.42 m/s), the fixed dive preset, 30 min
    /// output states with 30 s integration, 500 m acceptance, 1 km recovery radius, and a
    /// noiseless temperature sensor every 10 min below 1 m.
    ///
    /// ```
    /// use glider_core::{foundation::geo::GeoPoint, vehicle::mission::MissionSpec};
    /// let m = MissionSpec::reference(GeoPoint::new(-87.25, 29.93), GeoPoint::new(-87.63, 29.35));
    /// assert_eq!(m.output_states(), 121);
    /// ```
    pub fn reference(deployment: GeoPoint, recovery: GeoPoint) -> Self {
        Self {
            clock: Clock {
                start_utc: "2024-06-01T00:00:00Z".to_owned(),
                horizon_s: 60.0 * 3600.0,
                output_dt_s: 1800.0,
                integration_dt_s: 30.0,
            },
            fleet: vec![GliderSpec {
                id: "g1".to_owned(),
                deployment,
                recovery,
                recovery_radius_m: 1000.0,
                vehicle: Vehicle::reference(),
                dive: DivePolicy::preset(DivePreset::Fixed),
            }],
            waypoints: WaypointDefaults {
                acceptance_radius_m: 500.0,
                dwell_s: 0.0,
            },
            observation: ObservationSchedule {
                variable: "temperature".to_owned(),
                interval_s: 600.0,
                min_depth_m: 1.0,
                noise_std: 0.0,
                noise_seed: 0,
            },
        }
    }

    /// Checks every field; the first problem found is returned.
    pub fn validate(&self) -> Result<(), MissionError> {
        let c = &self.clock;
        if parse_utc(&c.start_utc).is_none() {
            return Err(MissionError::BadStart(c.start_utc.clone()));
        }
        positive("clock.horizon_s", c.horizon_s)?;
        positive("clock.integration_dt_s", c.integration_dt_s)?;
        positive("clock.output_dt_s", c.output_dt_s)?;
        at_most("clock.horizon_s", c.horizon_s, ceilings::HORIZON_S, || {
            format!(
                "is over {} years; no glider's batteries last so long (a Slocum on lithium primaries flies about one)",
                ceilings::HORIZON_S / YEAR_S
            )
        })?;
        if self.fleet.len() > ceilings::FLEET {
            return Err(MissionError::FleetTooLarge(self.fleet.len()));
        }
        // What a run holds in memory grows with these products, in the page's worker too.
        let gliders = self.fleet.len().max(1) as f64;
        if gliders * c.horizon_s / c.integration_dt_s > ceilings::STEPS {
            return Err(bad(
                "clock.horizon_s",
                c.horizon_s,
                format!(
                    "needs more than {:e} integration steps over the fleet: shorten the horizon or lengthen `clock.integration_dt_s` (the integration step)",
                    ceilings::STEPS
                ),
            ));
        }
        multiple_of("clock.output_dt_s", c.output_dt_s, c.integration_dt_s)?;
        multiple_of(
            "observation.interval_s",
            self.observation.interval_s,
            c.integration_dt_s,
        )?;
        if gliders * c.horizon_s / c.output_dt_s > ceilings::REPORTED {
            return Err(bad(
                "clock.output_dt_s",
                c.output_dt_s,
                format!(
                    "reports more than {:e} states over the fleet and horizon: lengthen it (the spacing of trajectory.csv) or shorten the horizon",
                    ceilings::REPORTED
                ),
            ));
        }
        if gliders * c.horizon_s / self.observation.interval_s > ceilings::REPORTED {
            return Err(bad(
                "observation.interval_s",
                self.observation.interval_s,
                format!(
                    "takes more than {:e} observations over the fleet and horizon: lengthen it or shorten the horizon",
                    ceilings::REPORTED
                ),
            ));
        }
        positive("waypoints.acceptance_radius_m", self.waypoints.acceptance_radius_m)?;
        at_most(
            "waypoints.acceptance_radius_m",
            self.waypoints.acceptance_radius_m,
            ceilings::ACCEPTANCE_RADIUS_M,
            radius_too_large,
        )?;
        non_negative("waypoints.dwell_s", self.waypoints.dwell_s)?;
        non_negative("observation.min_depth_m", self.observation.min_depth_m)?;
        non_negative("observation.noise_std", self.observation.noise_std)?;
        if self.fleet.is_empty() {
            return Err(MissionError::EmptyFleet);
        }
        for (k, g) in self.fleet.iter().enumerate() {
            if self.fleet[..k].iter().any(|o| o.id == g.id) {
                return Err(MissionError::DuplicateGlider(g.id.clone()));
            }
            let f = |name: &str| format!("fleet[{k}].{name}");
            for (name, p) in [("deployment", g.deployment), ("recovery", g.recovery)] {
                p.to_lonlat(&f(name))
                    .map_err(|source| MissionError::BadPoint { field: f(name), source })?;
            }
            positive(f("recovery_radius_m"), g.recovery_radius_m)?;
            positive(f("vehicle.speed_mps"), g.vehicle.speed_mps)?;
            positive(f("vehicle.max_turn_rate_deg_s"), g.vehicle.max_turn_rate_deg_s)?;
            positive(f("vehicle.max_vertical_speed_mps"), g.vehicle.max_vertical_speed_mps)?;
            at_most(f("vehicle.speed_mps"), g.vehicle.speed_mps, ceilings::SPEED_MPS, || {
                format!(
                    "is over {} m/s, faster than any glider flies (0.2–0.5 m/s through the water; about 1 with a thruster)",
                    ceilings::SPEED_MPS
                )
            })?;
            at_most(
                f("vehicle.max_vertical_speed_mps"),
                g.vehicle.max_vertical_speed_mps,
                ceilings::VERTICAL_SPEED_MPS,
                || {
                    format!(
                        "is over {} m/s, faster than any glider dives or climbs (0.1–0.3 m/s)",
                        ceilings::VERTICAL_SPEED_MPS
                    )
                },
            )?;
            at_most(
                f("vehicle.max_turn_rate_deg_s"),
                g.vehicle.max_turn_rate_deg_s,
                ceilings::TURN_RATE_DEG_S,
                || {
                    format!(
                        "is over {} °/s; gliders turn at a few degrees a second",
                        ceilings::TURN_RATE_DEG_S
                    )
                },
            )?;
            if let Some(fv) = &g.vehicle.flight {
                fv.check(g.dive.target_depth_m)
                    .map_err(|(field, value, reason)| bad(f(&format!("vehicle.flight.{field}")), value, reason))?;
            }
            let d = &g.dive;
            positive(f("dive.target_depth_m"), d.target_depth_m)?;
            if d.target_depth_m < MIN_DIVE_DEPTH_M {
                return Err(bad(
                    f("dive.target_depth_m"),
                    d.target_depth_m,
                    format!("is shallower than {MIN_DIVE_DEPTH_M} m, the shallowest dive a glider starts"),
                ));
            }
            at_most(f("dive.target_depth_m"), d.target_depth_m, ceilings::DEPTH_M, || {
                format!("is over {} m, deeper than the deepest ocean", ceilings::DEPTH_M)
            })?;
            non_negative(f("dive.min_altitude_m"), d.min_altitude_m)?;
            non_negative(f("dive.surface_interval_s"), d.surface_interval_s)?;
            non_negative(f("dive.surface_duration_s"), d.surface_duration_s)?;
            for (name, rate) in [
                ("dive.dive_rate_mps", d.dive_rate_mps),
                ("dive.climb_rate_mps", d.climb_rate_mps),
            ] {
                positive(f(name), rate)?;
                if rate > g.vehicle.max_vertical_speed_mps {
                    return Err(bad(f(name), rate, "exceeds vehicle.max_vertical_speed_mps"));
                }
            }
        }
        Ok(())
    }

    /// Number of reported states: one every `output_dt_s` from 0 to the horizon.
    pub fn output_states(&self) -> usize {
        (self.clock.horizon_s / self.clock.output_dt_s + 1e-9).floor() as usize + 1
    }

    /// Flies every glider at a flight tier: the reference Slocum ([`FlightVehicle::slocum`])
    /// for the flight tiers, none for `kinematic`.
    pub fn with_flight(mut self, tier: FlightTier) -> Self {
        for g in &mut self.fleet {
            g.vehicle.flight = (tier != FlightTier::Kinematic).then(|| FlightVehicle::slocum(tier));
        }
        self.with_flown_speeds()
    }

    /// Every glider with a flight model gets, as `vehicle.speed_mps`, the speed it will
    /// actually fly: its trim's steady yo-mean speed to the dive policy's target depth
    /// ([`FlightVehicle::yo_speed_mps`]), so that planners plan with it and preflight bounds
    /// the horizon with it. The flight tiers never fly `speed_mps` itself; a kinematic
    /// glider keeps its own.
    ///
    /// ```
    /// use glider_core::vehicle::{flight::vehicle::FlightTier, mission::MissionSpec};
    /// use glider_core::foundation::geo::GeoPoint;
    /// let m = MissionSpec::reference(GeoPoint::new(-88.0, 29.5), GeoPoint::new(-87.5, 29.2));
    /// let mut slow = m.clone().with_flight(FlightTier::SteadyFlight);
    /// assert!((slow.fleet[0].vehicle.speed_mps - 0.42).abs() < 0.005);
    /// slow.fleet[0].vehicle.flight.as_mut().unwrap().pump_cc = 200.0;
    /// let slow = slow.with_flown_speeds();
    /// assert!((slow.fleet[0].vehicle.speed_mps - 0.286).abs() < 0.001);
    /// assert_eq!(m.clone().with_flown_speeds(), m, "kinematic gliders keep their speed");
    /// ```
    pub fn with_flown_speeds(mut self) -> Self {
        for g in &mut self.fleet {
            if let Some(f) = g.vehicle.flight.filter(|f| f.tier != FlightTier::Kinematic)
                && let Some(u) = f.yo_speed_mps(g.dive.target_depth_m)
            {
                g.vehicle.speed_mps = u;
            }
        }
        self
    }

    /// Applies a dive preset to every glider.
    pub fn with_dive(mut self, preset: DivePreset) -> Self {
        for g in &mut self.fleet {
            g.dive = DivePolicy::preset(preset);
        }
        self
    }
}

/// A glider's spec converted to the engine's working units (radians, rad/s).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GliderWorking {
    pub deployment: LonLat,
    pub recovery: LonLat,
    pub max_turn_rate_rad_s: f64,
}

impl GliderSpec {
    pub(crate) fn working(&self) -> Result<GliderWorking, GeoError> {
        Ok(GliderWorking {
            deployment: self.deployment.to_lonlat("deployment")?,
            recovery: self.recovery.to_lonlat("recovery")?,
            max_turn_rate_rad_s: rad_from_deg(self.vehicle.max_turn_rate_deg_s),
        })
    }
}

/// Preflight numbers for one glider.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GliderPreflight {
    /// Glider id.
    pub glider_id: String,
    /// Geodesic deployment-to-recovery separation (km).
    pub separation_km: f64,
    /// Separation / through-water speed: no plan can finish sooner without help from currents (h).
    pub lower_bound_h: f64,
    /// Horizon minus lower bound (h).
    pub slack_h: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn reference_mission_has_121_states() {
        let m = MissionSpec::reference(GeoPoint::new(-88.0, 29.9), GeoPoint::new(-87.5, 29.4));
        m.validate().unwrap();
        assert_eq!(m.output_states(), 121);
    }

    #[test]
    fn bad_fields_are_named() {
        let base = MissionSpec::reference(GeoPoint::new(-88.0, 29.9), GeoPoint::new(-87.5, 29.4));
        let mut m = base.clone();
        m.fleet[0].vehicle.speed_mps = 0.0;
        assert!(
            m.validate()
                .unwrap_err()
                .to_string()
                .contains("fleet[0].vehicle.speed_mps")
        );
        let mut m = base.clone();
        m.fleet[0].vehicle.speed_mps = -0.4;
        assert!(m.validate().unwrap_err().to_string().contains("speed_mps"));
        // A slipped decimal point is caught; the fastest real gliders are not.
        let mut m = base.clone();
        m.fleet[0].vehicle.speed_mps = 4.2;
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("fleet[0].vehicle.speed_mps` = 4.2: is over 2 m/s"), "{e}");
        m.fleet[0].vehicle.speed_mps = 1.0;
        m.validate().unwrap();
        let mut m = base.clone();
        m.fleet[0].vehicle.max_turn_rate_deg_s = 180.0;
        assert!(
            m.validate()
                .unwrap_err()
                .to_string()
                .contains("max_turn_rate_deg_s` = 180: is over 90 °/s")
        );
        let mut m = base.clone();
        m.fleet[0].dive.target_depth_m = 12_000.0;
        assert!(
            m.validate()
                .unwrap_err()
                .to_string()
                .contains("= 12000: is over 11000 m, deeper than the deepest ocean")
        );
        // A turnaround too shallow to start a dive is refused by its field, not flown to a
        // "too shallow" stranding in 40 m of water.
        m.fleet[0].dive.target_depth_m = 0.5;
        let e = m.validate().unwrap_err().to_string();
        assert!(
            e.contains("`fleet[0].dive.target_depth_m` = 0.5: is shallower than 2 m"),
            "{e}"
        );
        m.fleet[0].dive.target_depth_m = 2.0;
        m.validate().unwrap();
        m.waypoints.acceptance_radius_m = 1e308;
        let e = m.validate().unwrap_err().to_string();
        assert!(
            e.contains("`waypoints.acceptance_radius_m` = 1e308: is over 100 km"),
            "{e}"
        );
        m.waypoints.acceptance_radius_m = 5_000.0;
        m.validate().unwrap();
        let mut m = base.clone();
        m.fleet[0].vehicle.max_vertical_speed_mps = 3.0;
        assert!(m.validate().unwrap_err().to_string().contains("max_vertical_speed_mps"));
        let mut m = base.clone();
        m.fleet.clear();
        assert_eq!(m.validate().unwrap_err(), MissionError::EmptyFleet);
        // A run too large to hold is refused before it flies, naming the field to change.
        let mut m = base.clone();
        m.fleet = (0..101)
            .map(|k| GliderSpec {
                id: format!("g{k}"),
                ..base.fleet[0].clone()
            })
            .collect();
        assert_eq!(m.validate().unwrap_err(), MissionError::FleetTooLarge(101));
        assert!(
            m.validate()
                .unwrap_err()
                .to_string()
                .contains("has 101 gliders, more than 100:")
        );
        m.fleet.truncate(100);
        m.validate().unwrap();
        let mut m = base.clone();
        m.clock.horizon_s = 3.0 * 365.25 * 86_400.0;
        assert!(m.validate().unwrap_err().to_string().contains("is over 2 years"));
        // A year of one glider at a 30 s output step is 1.05e6 states: over, at 60 s under.
        let mut m = base.clone();
        m.clock.horizon_s = 365.25 * 86_400.0;
        m.clock.output_dt_s = 30.0;
        assert!(
            m.validate()
                .unwrap_err()
                .to_string()
                .contains("`clock.output_dt_s` = 30: reports more than 1e6 states")
        );
        m.clock.output_dt_s = 60.0;
        m.validate().unwrap();
        m.observation.interval_s = 30.0;
        assert!(
            m.validate()
                .unwrap_err()
                .to_string()
                .contains("`observation.interval_s` = 30: takes more than 1e6 observations")
        );
        let mut m = base.clone();
        m.fleet[0].deployment.lat_deg = f64::NAN;
        assert!(m.validate().unwrap_err().to_string().contains("fleet[0].deployment"));
        let mut m = base.clone();
        m.clock.output_dt_s = 1000.0;
        m.clock.integration_dt_s = 300.0;
        assert!(matches!(m.validate().unwrap_err(), MissionError::NotAMultiple { .. }));
        let mut m = base;
        m.clock.start_utc = "yesterday".into();
        assert!(matches!(m.validate().unwrap_err(), MissionError::BadStart(_)));
    }

    #[test]
    fn utc_formatting_adds_mission_seconds() {
        let epoch = parse_utc("2024-06-01T00:00:00Z").unwrap();
        assert_eq!(format_utc(epoch, 90_061.5), "2024-06-02T01:01:01.500Z");
    }
}
