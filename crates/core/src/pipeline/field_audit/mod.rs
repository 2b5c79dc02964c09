//! The field audit: real glider dives replayed in the engine, and how far its predicted
//! surfacings land from where the gliders surfaced (the paper's held-out replay
//! segments and paired forcing comparison, on authentic deployments).
//!
//! A [`Segment`] is one dive between GPS fixes: the last fix before the dive to the
//! first fix after it, what the glider was told or did (its [`Steering`]), and the
//! depth-averaged current it reported at the surfacing before the dive. [`replay`]
//! flies it from the start fix for the segment's duration under one [`Forcing`] at one
//! flight tier; the predicted endpoint's geodesic distance to the real end fix is the
//! error. [`summary`] turns errors into medians, quartiles, bootstrap intervals, paired
//! improved/worsened counts and error growth with duration; [`fit`] fits the kinematic
//! speed on a deployment's earlier half only.
//!
//! The replay flies in open water unless a relief grid is given: a flat floor below the
//! deepest sample, no masks. The glider drifts at the surface from the start fix until
//! the dive begins, then flies yos to the segment's deepest depth until the end time
//! (the few minutes at the surface before the end fix are flown, not drifted); past its
//! last commanded waypoint it flies on along the last leg.

pub mod fit;
pub mod report;
pub mod summary;

use serde::{Deserialize, Serialize};

use crate::foundation::geo as geodesic;
use crate::foundation::geo::{BoundingBox, GeoError, GeoPoint, LocalMetric, LonLat, wrap_pi};
use crate::foundation::grid::{GridGeometry, SampleError};
use crate::foundation::provenance::Provenance;
use crate::vehicle::engine::{self, EngineError, VehicleStatus, World};
use crate::vehicle::flight::vehicle::FlightTier;
use crate::vehicle::mission::{MissionSpec, format_utc};
use crate::vehicle::plan::{Plan, PlanProvenance, Waypoint};
use crate::world::bathymetry::{Bathymetry, MaskSpec, OperationalMasks};
use crate::world::currents::{CurrentField, GriddedCurrent};

/// Integration step of a replay (s); the step is shortened so a whole number of steps
/// spans the segment exactly.
pub const REPLAY_DT_S: f64 = 5.0;
/// Acceptance radius of a commanded waypoint in a replay (m).
pub const WAYPOINT_ACCEPTANCE_M: f64 = 100.0;
/// How far ahead a held heading is flown to (m): a waypoint never reached.
const HEADING_REACH_M: f64 = 500_000.0;

/// Errors preparing or flying a replay (inputs, not vehicle outcomes).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AuditError {
    /// A segment's fixes or times are unusable.
    #[error("segment {segment}: {why}")]
    BadSegment {
        /// The segment's label.
        segment: String,
        /// What is wrong.
        why: String,
    },
    /// A position is not a valid point.
    #[error(transparent)]
    Geo(#[from] GeoError),
    /// The engine refused the replay's mission or plan.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// The open-water floor could not be built.
    #[error("open-water floor: {0}")]
    Floor(String),
}

/// A GPS fix: when and where (an I/O record: degrees, Unix seconds).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fix {
    /// Time (Unix seconds, UTC).
    pub t_unix_s: f64,
    /// Latitude (degrees).
    pub lat_deg: f64,
    /// Longitude (degrees).
    pub lon_deg: f64,
}

impl Fix {
    /// The fix's position.
    pub fn point(&self) -> GeoPoint {
        GeoPoint::new(self.lon_deg, self.lat_deg)
    }
}

/// Where a steering came from, in the order the audit prefers them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteeringSource {
    /// The commanded waypoint(s) (`c_wpt_lat/lon`).
    CommandedWaypoint,
    /// The commanded heading (`c_heading`).
    CommandedHeading,
    /// The measured heading (`m_heading`, or a data file's `heading`).
    MeasuredHeading,
    /// The previous segment's course over ground: what a pilot assumes with no record of
    /// heading or waypoint (IOOS DAC files carry neither as a rule).
    PreviousCourse,
}

impl SteeringSource {
    /// The source's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::CommandedWaypoint => "commanded-waypoint",
            Self::CommandedHeading => "commanded-heading",
            Self::MeasuredHeading => "measured-heading",
            Self::PreviousCourse => "previous-course",
        }
    }
}

/// Where a deployment's segment endpoints come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FixSource {
    /// GPS fixes the glider logged (Slocum `m_gps_lat/lon`).
    Gps,
    /// The positions a data file gives at a dive's first and last samples (IOOS DAC
    /// profiles): interpolated between GPS fixes, or dead reckoned, by whoever wrote the
    /// file, and timed at those samples rather than at a fix.
    FilePositions,
}

/// What the glider was told or did during a segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "kebab-case")]
pub enum Steering {
    /// Fly to these waypoints in turn (more than one where the waypoint switched
    /// mid-dive).
    Waypoints {
        /// The waypoints, in the order they were commanded.
        points: Vec<GeoPoint>,
    },
    /// Hold this heading (the time-weighted circular mean of what was commanded or
    /// measured underwater).
    Heading {
        /// Heading (degrees clockwise from true north).
        heading_deg: f64,
        /// Commanded or measured.
        source: SteeringSource,
    },
}

impl Steering {
    /// Where the steering came from.
    pub fn source(&self) -> SteeringSource {
        match self {
            Self::Waypoints { .. } => SteeringSource::CommandedWaypoint,
            Self::Heading { source, .. } => *source,
        }
    }
}

/// One dive between GPS fixes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// The deployment's name.
    pub deployment: String,
    /// Index of the segment in its deployment (0-based, time order).
    pub index: usize,
    /// The last fix before the dive.
    pub start: Fix,
    /// The first fix after it.
    pub end: Fix,
    /// When the glider first went below the dive threshold (Unix seconds).
    pub dive_start_unix_s: f64,
    /// Deepest depth sampled in the segment (m).
    pub max_depth_m: f64,
    /// What it was told or did.
    pub steering: Steering,
    /// The depth-averaged current (east, north; m/s) the glider reported at the surfacing
    /// before the dive, computed from the previous dive: never this segment's own, which
    /// comes from the displacement being predicted. `None` on a deployment's first segment.
    pub persistence_mps: Option<[f64; 2]>,
}

impl Segment {
    /// Duration from start fix to end fix (s).
    pub fn duration_s(&self) -> f64 {
        self.end.t_unix_s - self.start.t_unix_s
    }

    /// `deployment#index`, for messages.
    pub fn label(&self) -> String {
        format!("{}#{}", self.deployment, self.index)
    }
}

/// A forcing hypothesis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Hypothesis {
    /// No current.
    NoCurrent,
    /// The current reported at the previous surfacing, uniform in space, depth and time.
    Persistence,
    /// A current file the user supplied, where it covers the segment.
    File,
}

impl Hypothesis {
    /// Every hypothesis, in report order.
    pub const ALL: [Self; 3] = [Self::NoCurrent, Self::Persistence, Self::File];

    /// The hypothesis's name (`no-current`, `persistence`, `file`), as in CSV columns.
    pub fn name(self) -> &'static str {
        match self {
            Self::NoCurrent => "no-current",
            Self::Persistence => "persistence",
            Self::File => "file",
        }
    }
}

/// The current a replay flies in.
#[derive(Debug, Clone, Copy)]
pub enum Forcing<'a> {
    /// Still water.
    None,
    /// One velocity (east, north; m/s) everywhere and always.
    Uniform([f64; 2]),
    /// A gridded field whose times count from `epoch_unix_s`.
    Field {
        /// The field.
        field: &'a GriddedCurrent,
        /// The field's time origin (Unix seconds).
        epoch_unix_s: f64,
    },
}

/// A forcing seen from a replay whose clock starts at `start_unix_s`.
struct Shifted<'a> {
    forcing: Forcing<'a>,
    start_unix_s: f64,
}

impl CurrentField for Shifted<'_> {
    fn velocity(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<[f64; 2], SampleError> {
        match self.forcing {
            Forcing::None => Ok([0.0, 0.0]),
            Forcing::Uniform(v) => Ok(v),
            Forcing::Field { field, epoch_unix_s } => field.sample(p, depth_m, t_s + self.start_unix_s - epoch_unix_s),
        }
    }
}

/// How a replay flies: the tier and, for the kinematic tier, the speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle {
    /// Flight tier.
    pub tier: FlightTier,
    /// Through-water speed of a kinematic glider (m/s); the reference vehicle's if `None`.
    /// The flight tiers fly their own glide.
    pub speed_mps: Option<f64>,
}

/// One replayed segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Replayed {
    /// Where the engine put the glider at the end time.
    pub predicted: GeoPoint,
    /// Geodesic distance from the prediction to the real end fix (m).
    pub error_m: f64,
    /// The engine's final status (`horizon_reached` unless something ended the flight).
    pub status: VehicleStatus,
}

/// The ground a replay flies over: a relief grid, or open water.
pub struct Ground {
    bathymetry: Bathymetry,
    masks: OperationalMasks,
}

impl Ground {
    /// Open water: a flat floor `floor_m` deep over `bbox` (plus a 0.5° margin), no masks.
    pub fn open_water(bbox: BoundingBox, floor_m: f64) -> Result<Self, AuditError> {
        let m = 0.5;
        let b = BoundingBox::new(
            bbox.west_deg - m,
            (bbox.south_deg - m).max(-89.0),
            bbox.east_deg + m,
            (bbox.north_deg + m).min(89.0),
        )?;
        let g = GridGeometry::covering(&b, 0.05).map_err(|e| AuditError::Floor(e.to_string()))?;
        let grid = crate::foundation::grid::Grid2::new("floor", g, vec![floor_m as f32; g.cells()])
            .map_err(|e| AuditError::Floor(e.to_string()))?;
        let bathymetry = Bathymetry::new(grid, Provenance::generator("open-water-floor", &floor_m))
            .map_err(|e| AuditError::Floor(e.to_string()))?;
        Self::over(bathymetry)
    }

    /// A relief grid (grounding and land end a replay where they would end a glider).
    pub fn over(bathymetry: Bathymetry) -> Result<Self, AuditError> {
        let masks = OperationalMasks::new(MaskSpec::default()).map_err(|e| AuditError::Floor(e.to_string()))?;
        Ok(Self { bathymetry, masks })
    }
}

/// The replay's plan: the commanded waypoints, then on along the last leg (a glider that
/// reached its last known waypoint went on to one the data do not name, not nowhere); or
/// a point far along the held heading.
fn replay_waypoints(seg: &Segment) -> Result<Vec<GeoPoint>, AuditError> {
    let from = seg.start.point().to_lonlat("start fix")?;
    match &seg.steering {
        Steering::Waypoints { points } if !points.is_empty() => {
            let last = points[points.len() - 1].to_lonlat("waypoint")?;
            let before = match points.len() {
                1 => from,
                n => points[n - 2].to_lonlat("waypoint")?,
            };
            let (east_m, north_m) = LocalMetric::new(before.lat_rad).offset_m(before, last);
            let on = (libm::hypot(east_m, north_m) > 1.0).then(|| ahead(last, libm::atan2(east_m, north_m)));
            let mut out = points.clone();
            out.extend(on.map(LonLat::to_geo));
            Ok(out)
        }
        Steering::Waypoints { .. } => Err(AuditError::BadSegment {
            segment: seg.label(),
            why: "waypoint steering with no waypoint".into(),
        }),
        Steering::Heading { heading_deg, .. } => Ok(vec![
            ahead(from, crate::foundation::geo::rad_from_deg(*heading_deg)).to_geo(),
        ]),
    }
}

/// The point [`HEADING_REACH_M`] from `from` at `bearing_rad` as the engine's pursuit
/// steering measures bearings (its local metric at their mid latitude), so a glider aimed
/// at it from `from` holds exactly that heading. A geodesic would not: at 48° N a point
/// 500 km away along a geodesic bears up to 2.5° off its initial azimuth in that metric.
fn ahead(from: LonLat, bearing_rad: f64) -> LonLat {
    let metric = LocalMetric::new(from.lat_rad);
    let (east_m, north_m) = (
        HEADING_REACH_M * libm::sin(bearing_rad),
        HEADING_REACH_M * libm::cos(bearing_rad),
    );
    let (mut dlat, mut dlon) = (0.0, 0.0);
    for _ in 0..8 {
        let (e, n) = metric.at(from.lat_rad + 0.5 * dlat);
        (dlat, dlon) = (north_m / n, east_m / e);
    }
    let limit = core::f64::consts::FRAC_PI_2 - 1e-6;
    LonLat::new(wrap_pi(from.lon_rad + dlon), (from.lat_rad + dlat).clamp(-limit, limit))
}

/// The mission of one replay: one glider from the start fix for the segment's duration.
fn replay_mission(seg: &Segment, vehicle: Vehicle, last: GeoPoint) -> Result<MissionSpec, AuditError> {
    let duration_s = seg.duration_s();
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(AuditError::BadSegment {
            segment: seg.label(),
            why: format!("end fix is not after the start fix ({duration_s} s)"),
        });
    }
    let steps = (duration_s / REPLAY_DT_S).ceil().max(1.0);
    let dt_s = duration_s / steps;
    let mut m = MissionSpec::reference(seg.start.point(), last);
    let t0 = libm::floor(seg.start.t_unix_s);
    m.clock.start_utc = format_utc(t0 as i64, seg.start.t_unix_s - t0);
    m.clock.horizon_s = duration_s;
    m.clock.integration_dt_s = dt_s;
    m.clock.output_dt_s = duration_s;
    m.observation.interval_s = duration_s;
    m.waypoints.acceptance_radius_m = WAYPOINT_ACCEPTANCE_M;
    let g = &mut m.fleet[0];
    g.id = "replay".into();
    g.recovery_radius_m = 1.0;
    g.dive.name = "replay".into();
    g.dive.target_depth_m = seg.max_depth_m.max(1.0);
    g.dive.surface_interval_s = duration_s + 3600.0;
    g.dive.surface_duration_s = (seg.dive_start_unix_s - seg.start.t_unix_s).clamp(0.0, duration_s);
    let mut m = m.with_flight(vehicle.tier);
    if vehicle.tier == FlightTier::Kinematic
        && let Some(u) = vehicle.speed_mps
    {
        m.fleet[0].vehicle.speed_mps = u;
    }
    Ok(m)
}

/// Flies `seg` under `forcing` with `vehicle` over `ground` and measures the error.
///
/// ```
/// use glider_core::pipeline::field_audit::*;
/// use glider_core::foundation::geo::BoundingBox;
/// use glider_core::vehicle::flight::vehicle::FlightTier;
/// let seg = Segment {
///     deployment: "d".into(), index: 0,
///     start: Fix { t_unix_s: 1.6e9, lat_deg: 48.0, lon_deg: -123.0 },
///     end: Fix { t_unix_s: 1.6e9 + 3600.0, lat_deg: 48.0, lon_deg: -123.0 },
///     dive_start_unix_s: 1.6e9, max_depth_m: 50.0,
///     steering: Steering::Heading { heading_deg: 90.0, source: SteeringSource::MeasuredHeading },
///     persistence_mps: None,
/// };
/// let ground = Ground::open_water(BoundingBox::new(-123.1, 47.9, -122.9, 48.1).unwrap(), 150.0).unwrap();
/// let v = Vehicle { tier: FlightTier::Kinematic, speed_mps: Some(0.25) };
/// let r = replay(&seg, &ground, Forcing::None, v).unwrap();
/// assert!((r.error_m - 900.0).abs() < 1.0, "an hour east at 0.25 m/s: {}", r.error_m);
/// ```
pub fn replay(seg: &Segment, ground: &Ground, forcing: Forcing<'_>, vehicle: Vehicle) -> Result<Replayed, AuditError> {
    let points = replay_waypoints(seg)?;
    let last = *points.last().unwrap_or(&seg.start.point());
    let mission = replay_mission(seg, vehicle, last)?;
    let currents = Shifted {
        forcing,
        start_unix_s: seg.start.t_unix_s,
    };
    let plan = Plan {
        glider_id: "replay".into(),
        waypoints: points.iter().map(|&p| Waypoint::at(p, &mission.waypoints)).collect(),
        provenance: PlanProvenance {
            planner: "field-audit".into(),
            version: "1".into(),
            seed: 0,
            params: serde_json::Value::Null,
        },
    };
    let world = World {
        bathymetry: &ground.bathymetry,
        masks: &ground.masks,
        currents: &currents,
        mission: &mission,
    };
    mission.validate().map_err(EngineError::from)?;
    let run = engine::run_glider(world, &mission.fleet[0], &plan)?;
    let end = run.track.last().copied().ok_or_else(|| AuditError::BadSegment {
        segment: seg.label(),
        why: "the engine flew no step".into(),
    })?;
    let predicted = GeoPoint::new(end.lon_deg, end.lat_deg);
    Ok(Replayed {
        predicted,
        error_m: distance_m(predicted, seg.end.point())?,
        status: run.summary.status,
    })
}

/// Geodesic distance between two points (m).
pub fn distance_m(a: GeoPoint, b: GeoPoint) -> Result<f64, AuditError> {
    Ok(geodesic::inverse(a.to_lonlat("point")?, b.to_lonlat("point")?)?.distance_m)
}

#[cfg(test)]
mod tests;
