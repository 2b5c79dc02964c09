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

use super::kinematic::Glider;
use super::surfacing::SurfacingFix;
use super::{EngineError, Event, EventKind, GliderRun, State, World};
use crate::vehicle::mission::GliderSpec;
use crate::vehicle::plan::{Plan, PlanError, Waypoint};
use crate::world::currents::CurrentField;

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
/// [`EventKind::Replanned`] of `events` applied in order (each keeps the waypoints before
/// its `from_index`, then its `at` and its new waypoints), indexed as the engine's states
/// index their active waypoint.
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
/// let events = [Event { t_s: 7500.0, kind: EventKind::Replanned { from_index: 1, at: w(-87.95), waypoints: vec![w(-87.5)] } }];
/// let flown = flown_plan(&plan, &events);
/// assert_eq!(flown.waypoints, vec![w(-88.0), w(-87.95), w(-87.5)]);
/// ```
pub fn flown_plan(plan: &Plan, events: &[Event]) -> Plan {
    let mut flown = plan.clone();
    for e in events {
        if let EventKind::Replanned {
            from_index,
            at,
            waypoints,
        } = &e.kind
        {
            flown.waypoints.truncate(*from_index);
            flown.waypoints.push(*at);
            flown.waypoints.extend_from_slice(waypoints);
        }
    }
    flown
}
