//! The headless mission engine: kinematic execution of a plan under currents,
//! bathymetry and masks, producing the executed 4D trajectory of every glider.
//!
//! Ground velocity is v_g = v_w + v_c(x, y, z, t): the commanded through-water velocity
//! plus the current sampled at the executed state. Each integration step advances the
//! position once with classical RK4 on that sum (four current samples along the step,
//! one displacement), so the current is applied exactly once per step. Heading turns
//! toward the active waypoint within the turn-rate limit; depth follows the sawtooth of
//! the dive policy within the vertical-rate limits and the clearance rule.
//!
//! Vehicle outcomes — recovered, grounded, on land, in a no-go zone, out of the domain,
//! horizon reached — are [`VehicleStatus`] values on the trajectory, never errors.

mod drift;
mod flight;
mod kinematic;
mod stepper;
mod surfacing;

use serde::{Deserialize, Serialize};

pub use drift::{
    BatchFlow, DrifterStatus, Drifters, FnAt, FnFlow, Geographic, Planar, Sampler, Scheme, Space, advect,
    geographic_velocity,
};
pub use kinematic::run_glider;
pub use stepper::{GliderStepper, flown_plan};
pub use surfacing::{DeadReckoned, Fix, SurfacingFix};

use crate::vehicle::mission::MissionSpec;
use crate::vehicle::plan::{FleetPlan, PlanError};
use crate::world::bathymetry::{Bathymetry, OperationalMasks};
use crate::world::currents::CurrentField;

/// Where the vehicle is in its dive cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DivePhase {
    /// At the surface (no through-water motion; drifting).
    Surface,
    /// Descending.
    Descending,
    /// Climbing.
    Climbing,
}

/// The vehicle's state in the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleStatus {
    /// Flying toward the active waypoint.
    Underway,
    /// Loitering at a reached waypoint.
    Dwelling,
    /// Plan complete, heading to the recovery point.
    Homing,
    /// Picked up at the surface within the recovery radius (terminal).
    Recovered,
    /// Hit the seabed (terminal, hard violation).
    Grounded,
    /// Entered water of zero depth: land (terminal, hard violation).
    OnLand,
    /// Entered a no-go zone (terminal, hard violation).
    InNoGo,
    /// Left the bathymetry grid or the current support (terminal, hard violation).
    OutOfDomain,
    /// At the surface in water too shallow to dive, so unable to make headway
    /// (terminal, hard violation): where a plan across land or a shoal ends.
    Stranded,
    /// The mission horizon arrived before recovery (terminal).
    HorizonReached,
}

impl VehicleStatus {
    /// Whether the run has ended.
    pub fn is_terminal(self) -> bool {
        !matches!(self, Self::Underway | Self::Dwelling | Self::Homing)
    }

    /// Whether the status is a hard violation.
    pub fn is_hard_violation(self) -> bool {
        matches!(
            self,
            Self::Grounded | Self::OnLand | Self::InNoGo | Self::OutOfDomain | Self::Stranded
        )
    }

    /// Whether the vehicle is in the water and working (sensor may sample).
    pub fn in_water(self) -> bool {
        matches!(self, Self::Underway | Self::Dwelling | Self::Homing)
    }
}

/// One executed state (an I/O record: degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Time since the mission epoch (s).
    pub t_s: f64,
    /// Longitude (degrees).
    pub lon_deg: f64,
    /// Latitude (degrees).
    pub lat_deg: f64,
    /// Depth (m, positive down).
    pub depth_m: f64,
    /// Heading (degrees clockwise from north, [0, 360)).
    pub heading_deg: f64,
    /// Height above the seabed (m); `None` off the grid.
    pub altitude_m: Option<f64>,
    /// Eastward current at the state (m/s); `None` where undefined.
    pub current_u_mps: Option<f64>,
    /// Northward current at the state (m/s); `None` where undefined.
    pub current_v_mps: Option<f64>,
    /// Dive phase.
    pub phase: DivePhase,
    /// Vehicle status.
    pub status: VehicleStatus,
    /// Index of the active waypoint (equals the plan length once the plan is complete).
    pub waypoint: usize,
    /// Water at this state is shallower than the shallow threshold.
    pub in_shallow: bool,
}

/// Something that happened during the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum EventKind {
    /// A waypoint's acceptance radius was entered.
    WaypointReached {
        /// Waypoint index.
        index: usize,
    },
    /// Dwell at a waypoint ended.
    DwellComplete {
        /// Waypoint index.
        index: usize,
    },
    /// Every waypoint has been reached.
    PlanComplete,
    /// A dive began.
    DiveStart,
    /// Altitude fell below the minimum (soft violation).
    ClearanceViolation {
        /// Altitude at the violation (m).
        altitude_m: f64,
    },
    /// A closed-loop planner replaced the waypoints from `from_index` on at a surfacing:
    /// they became `at`, the glider's position (a waypoint already reached, where the new
    /// leg starts), then `waypoints` (none sends the glider to its recovery point).
    Replanned {
        /// Index of the first waypoint replaced (the one then being flown to).
        from_index: usize,
        /// The glider's position when re-planned.
        at: crate::vehicle::plan::Waypoint,
        /// The new waypoints.
        waypoints: Vec<crate::vehicle::plan::Waypoint>,
    },
    /// A closed-loop planner's answer at a surfacing was refused or never came; the glider
    /// kept its waypoints, as a real glider does without new orders.
    ReplanFailed {
        /// Why, naming the call and the field.
        reason: String,
        /// The answer did not come within the time limit: wall time is not reproducible,
        /// so a run with such an event may not repeat.
        timed_out: bool,
    },
    /// The run ended with this status.
    Terminal {
        /// Final status.
        status: VehicleStatus,
        /// Why, in words (e.g. the out-of-support axis).
        detail: String,
    },
}

/// A timed event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// When (s since epoch).
    pub t_s: f64,
    /// What.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// Operational summary of one glider's run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Final status.
    pub status: VehicleStatus,
    /// All plan waypoints reached (with dwell) before the end.
    pub completed: bool,
    /// Recovered before the horizon.
    pub recovered: bool,
    /// Time of recovery (s), if recovered.
    pub recovery_time_s: Option<f64>,
    /// Time the run ended (recovery, violation, or horizon) (s).
    pub end_time_s: f64,
    /// Ground-track length, surface drift included (m).
    pub executed_distance_m: f64,
    /// Distance flown through the water (m).
    pub through_water_distance_m: f64,
    /// Dives begun.
    pub dives: u32,
    /// Hard violations (0 or 1: every hard violation ends the run).
    pub hard_violations: u32,
    /// Integration steps with altitude below the minimum.
    pub clearance_violations: u32,
    /// Smallest altitude above the seabed while submerged (m).
    pub min_altitude_m: Option<f64>,
    /// Time spent in shallow water (s).
    pub shallow_time_s: f64,
    /// Waypoints reached.
    pub waypoints_reached: usize,
    /// Hydraulic work of the buoyancy pump (J); flight tiers only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pump_work_j: Option<f64>,
}

/// The executed run of one glider.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GliderRun {
    /// Glider id.
    pub glider_id: String,
    /// States every output step from 0 to the horizon; after the run ends they repeat
    /// the final position with the final status.
    pub states: Vec<State>,
    /// States every integration step until the run ended (the dive/climb detail).
    pub track: Vec<State>,
    /// Events in time order.
    pub events: Vec<Event>,
    /// Operational summary.
    pub summary: RunSummary,
}

/// What the engine needs besides the plan: the frozen world and the mission.
#[derive(Debug)]
pub struct World<'a, C: CurrentField> {
    /// Seabed depth.
    pub bathymetry: &'a Bathymetry,
    /// Masks.
    pub masks: &'a OperationalMasks,
    /// Currents.
    pub currents: &'a C,
    /// Mission.
    pub mission: &'a MissionSpec,
}

// Manual impls: a derive would demand `C: Copy`, but only references are copied.
impl<C: CurrentField> Clone for World<'_, C> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<C: CurrentField> Copy for World<'_, C> {}

/// Errors that stop the engine before it starts (inputs, not vehicle outcomes).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    /// The mission spec is invalid.
    #[error(transparent)]
    Mission(#[from] crate::vehicle::mission::MissionError),
    /// The plan is invalid.
    #[error(transparent)]
    Plan(#[from] PlanError),
}

/// Runs every glider of the fleet on its plan. Gliders do not interact.
pub fn run_fleet<C: CurrentField>(world: World<'_, C>, plan: &FleetPlan) -> Result<Vec<GliderRun>, EngineError> {
    world.mission.validate()?;
    if plan.plans.len() != world.mission.fleet.len() {
        return Err(PlanError::FleetMismatch(format!(
            "{} plans for {} gliders",
            plan.plans.len(),
            world.mission.fleet.len()
        ))
        .into());
    }
    world
        .mission
        .fleet
        .iter()
        .zip(&plan.plans)
        .map(|(glider, p)| run_glider(world, glider, p))
        .collect()
}
