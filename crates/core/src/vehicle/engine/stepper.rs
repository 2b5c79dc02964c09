//! The engine paused at surfacings, for closed-loop planning: [`GliderStepper`] flies one
//! glider to its next scheduled surfacing and reports what the glider itself knows there
//! ([`SurfacingFix`]: its GPS fixes, its dead-reckoned track and its depth-averaged
//! current estimate), then takes replacement waypoints or none and flies on.
//!
//! The glider's dead reckoning integrates its through-water velocity from the last fix
//! before the dive (a perfect compass and speed estimate); the difference between the
//! fix on surfacing and the dead-reckoned position, divided by the time submerged, is the
//! depth-averaged current a Slocum reports as `m_water_vx/vy`. Nothing here reads the
//! current field: it is what the vehicle would compute.
//!
//! A run paused and resumed with no replacement is bit-identical to [`super::run_glider`],
//! which is this loop with nothing asked.

use serde::{Deserialize, Serialize};

use super::kinematic::Glider;
use super::{EngineError, Event, EventKind, GliderRun, State, VehicleStatus, World};
use crate::foundation::geo::{LonLat, deg_from_rad, rad_from_deg};
use crate::vehicle::mission::GliderSpec;
use crate::vehicle::plan::{Plan, PlanError, Waypoint};
use crate::world::currents::CurrentField;

/// A GPS fix (or a dead-reckoned position) at a time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fix {
    /// Time (s since the mission epoch).
    pub t_s: f64,
    /// Longitude (degrees).
    pub lon_deg: f64,
    /// Latitude (degrees).
    pub lat_deg: f64,
}

impl Fix {
    pub(super) fn at(t_s: f64, p: LonLat) -> Self {
        Self {
            t_s,
            lon_deg: deg_from_rad(p.lon_rad),
            lat_deg: deg_from_rad(p.lat_rad),
        }
    }

    pub(super) fn position(&self) -> LonLat {
        LonLat::new(rad_from_deg(self.lon_deg), rad_from_deg(self.lat_deg))
    }
}

/// A dead-reckoned position while submerged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DeadReckoned {
    /// Time (s since the mission epoch).
    pub t_s: f64,
    /// Longitude (degrees).
    pub lon_deg: f64,
    /// Latitude (degrees).
    pub lat_deg: f64,
    /// Depth (m).
    pub depth_m: f64,
}

impl DeadReckoned {
    pub(super) fn at(t_s: f64, p: LonLat, depth_m: f64) -> Self {
        let f = Fix::at(t_s, p);
        Self {
            t_s,
            lon_deg: f.lon_deg,
            lat_deg: f.lat_deg,
            depth_m,
        }
    }
}

/// What a glider knows when it surfaces on schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfacingFix {
    /// Glider id.
    pub glider_id: String,
    /// Time of surfacing (s since the mission epoch).
    pub t_s: f64,
    /// The last fix before the dive that just ended.
    pub dive_fix: Fix,
    /// The fix on surfacing.
    pub fix: Fix,
    /// Dead-reckoned positions every output step of the dive.
    pub dead_reckoned: Vec<DeadReckoned>,
    /// Where dead reckoning put the glider on surfacing.
    pub dead_reckoned_end: Fix,
    /// (fix − dead-reckoned end) / time submerged, east and north (m/s).
    pub depth_averaged_current_mps: [f64; 2],
    /// Index of the waypoint being flown to (the plan's length once it is complete).
    pub active_waypoint: usize,
    /// The waypoints being flown, those already reached included.
    pub waypoints: Vec<Waypoint>,
    /// The glider's status (underway, dwelling or homing).
    pub status: VehicleStatus,
}

/// One glider's run, paused at each scheduled surfacing.
pub struct GliderStepper<'a, C: CurrentField>(Glider<'a, C>);

impl<'a, C: CurrentField> GliderStepper<'a, C> {
    /// A glider at its deployment point, before its first dive.
    pub fn new(world: World<'a, C>, spec: &'a GliderSpec, plan: &Plan) -> Result<Self, EngineError> {
        Glider::new(world, spec, plan).map(Self)
    }

    /// Flies to the next scheduled surfacing (`Some`) or to the end of the run (`None`).
    pub fn advance(&mut self) -> Option<SurfacingFix> {
        self.0.advance()
    }

    /// Replaces the waypoints from the active one on (an empty list sends the glider to
    /// its recovery point), recorded as an event.
    pub fn replan(&mut self, waypoints: &[Waypoint]) -> Result<(), PlanError> {
        self.0.replan(waypoints)
    }

    /// Records a refused or missing answer; the glider keeps its waypoints.
    pub fn replan_failed(&mut self, reason: String, timed_out: bool) {
        self.0.replan_failed(reason, timed_out);
    }

    /// The integration-step states flown so far.
    pub fn track(&self) -> &[State] {
        self.0.track()
    }

    /// Ends the run after [`GliderStepper::advance`] returned `None`.
    pub fn finish(self) -> GliderRun {
        self.0.finish()
    }
}

/// The waypoints a glider actually flew toward: `plan` with every
/// [`EventKind::Replanned`] of `events` applied in order.
///
/// ```
/// use glider_core::vehicle::engine::{Event, EventKind, flown_plan};
/// use glider_core::vehicle::plan::{Plan, PlanProvenance, Waypoint};
/// let w = |lon_deg| Waypoint { lon_deg, lat_deg: 29.0, acceptance_radius_m: 500.0, dwell_s: 0.0 };
/// let plan = Plan {
///     glider_id: "g1".into(),
///     waypoints: vec![w(-88.0), w(-87.9), w(-87.8)],
///     provenance: PlanProvenance { planner: "x".into(), version: "1".into(), seed: 0, params: serde_json::Value::Null },
/// };
/// let events = [Event { t_s: 7500.0, kind: EventKind::Replanned { from_index: 1, waypoints: vec![w(-87.5)] } }];
/// let flown = flown_plan(&plan, &events);
/// assert_eq!(flown.waypoints, vec![w(-88.0), w(-87.5)]);
/// ```
pub fn flown_plan(plan: &Plan, events: &[Event]) -> Plan {
    let mut flown = plan.clone();
    for e in events {
        if let EventKind::Replanned { from_index, waypoints } = &e.kind {
            flown.waypoints.truncate(*from_index);
            flown.waypoints.extend_from_slice(waypoints);
        }
    }
    flown
}
