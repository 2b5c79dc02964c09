//! Closed-loop planning: what a planner is told at each scheduled surfacing of each glider
//! ([`Surfacing`]) and how it answers ([`Reply`]), behind one trait ([`Replanner`]) that
//! built-in planners, outside processes (the CLI) and page workers all implement. The
//! loop that asks is [`crate::pipeline::closed_loop`].
//!
//! A surfacing carries only what the glider itself would know and report: its GPS fixes,
//! its dead-reckoned track and its depth-averaged current estimate, its own accepted
//! observations so far (measured values, noise included) and the time left, and a new
//! forecast of the currents when one was issued since the planner last heard. Nothing else
//! of the hidden reference, and nothing of the truth currents, reaches a planner.

use serde::{Deserialize, Serialize};

use crate::science::observe::Observation;
use crate::vehicle::engine::SurfacingFix;
use crate::vehicle::plan::Waypoint;
use crate::world::currents::CurrentSpec;

/// One glider's accepted observations, as columns (one entry per observation, time order).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct OwnObservations {
    /// Times (s since the mission epoch).
    pub t_s: Vec<f64>,
    /// Longitudes (degrees).
    pub lon_deg: Vec<f64>,
    /// Latitudes (degrees).
    pub lat_deg: Vec<f64>,
    /// Depths (m).
    pub depth_m: Vec<f64>,
    /// Measured values (the reference plus the sensor's noise), in the view's units.
    pub value: Vec<f64>,
}

impl OwnObservations {
    /// The accepted observations (QC flag 1) among `obs`.
    pub fn accepted(obs: &[Observation]) -> Self {
        let mut out = Self::default();
        for o in obs.iter().filter(|o| o.accepted()) {
            let Some(v) = o.value else { continue };
            out.t_s.push(o.t_s);
            out.lon_deg.push(o.lon_deg);
            out.lat_deg.push(o.lat_deg);
            out.depth_m.push(o.depth_m);
            out.value.push(v);
        }
        out
    }

    /// How many.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// What a closed-loop planner is told when a glider surfaces on schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Surfacing {
    /// The glider's position in the fleet.
    pub glider_index: usize,
    /// What the glider knows: fixes, dead reckoning, depth-averaged current, waypoints.
    #[serde(flatten)]
    pub fix: SurfacingFix,
    /// Mission time left (s).
    pub time_left_s: f64,
    /// The glider's accepted observations since deployment.
    pub observations: OwnObservations,
    /// Standard deviation of the sensor's noise (the view's units).
    pub noise_std: f64,
    /// A forecast of the currents issued since the planner last heard (at most one, the
    /// latest): it replaces the view's currents from now on. Absent at most surfacings,
    /// and always when planners see the truth or a single forecast.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forecast: Option<IssuedForecast>,
}

/// A refreshed forecast of the currents, as a surfacing delivers it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IssuedForecast {
    /// When it was issued (s since the mission epoch).
    pub issued_s: f64,
    /// The currents, in the view's `currents` encoding.
    pub currents: CurrentSpec,
}

impl Surfacing {
    /// The call, in words, for messages: ``surfacing of `g1` at t = 7500 s``.
    pub fn call(&self) -> String {
        format!("surfacing of `{}` at t = {} s", self.fix.glider_id, self.fix.t_s)
    }
}

/// A planner's answer at a surfacing.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// Fly on with the waypoints as they are.
    Keep,
    /// Replace the waypoints from the active one on (empty: head for recovery).
    Replace(Vec<Waypoint>),
    /// No usable answer: the glider keeps its waypoints and the result records why.
    Failed {
        /// Why, naming the call and the field.
        reason: String,
        /// The answer did not come in time.
        timed_out: bool,
        /// Ask again at later surfacings (false once the planner is gone).
        retry: bool,
    },
}

/// A planner that is asked again at every scheduled surfacing of every glider, in time
/// order (fleet order at equal times).
pub trait Replanner {
    /// The answer at `surfacing`; `None` pauses the mission because the answer is not ready
    /// yet (the page's asynchronous workers), see [`crate::pipeline::closed_loop`].
    fn on_surfacing(&mut self, surfacing: &Surfacing) -> Option<Reply>;
}
