//! What a glider knows when it surfaces on schedule ([`SurfacingFix`]): its last fix
//! before the dive, its fix on surfacing, its dead-reckoned track between them and the
//! depth-averaged current that follows from the two (see [`super::GliderStepper`]).

use serde::{Deserialize, Serialize};

use super::VehicleStatus;
use crate::foundation::geo::{LonLat, deg_from_rad, rad_from_deg};
use crate::vehicle::plan::Waypoint;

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
