//! Plans: ordered waypoints with acceptance radius and dwell, and the provenance of the
//! planner that made them; validation against the grid and masks.
//!
//! A plan is the only thing a planner hands to the engine, whichever planner it is:
//! hand-drawn, built-in, or imported from an external method.

use serde::{Deserialize, Serialize};

use crate::foundation::geo::{GeoPoint, LonLat, inverse};
use crate::vehicle::mission::{MissionSpec, WaypointDefaults};
use crate::world::bathymetry::{Bathymetry, OperationalMasks, PointClass};

/// One waypoint of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// Longitude (degrees east).
    pub lon_deg: f64,
    /// Latitude (degrees north).
    pub lat_deg: f64,
    /// The waypoint is reached within this horizontal distance (m).
    pub acceptance_radius_m: f64,
    /// Time to loiter at the waypoint once reached (s).
    pub dwell_s: f64,
}

impl Waypoint {
    /// A waypoint at a point with the mission's default acceptance radius and dwell.
    pub fn at(p: GeoPoint, defaults: &WaypointDefaults) -> Self {
        Self {
            lon_deg: p.lon_deg,
            lat_deg: p.lat_deg,
            acceptance_radius_m: defaults.acceptance_radius_m,
            dwell_s: defaults.dwell_s,
        }
    }

    /// The waypoint position.
    pub fn point(&self) -> GeoPoint {
        GeoPoint::new(self.lon_deg, self.lat_deg)
    }
}

/// A waypoint as an outside planner answers it or a person writes it in a plan.json: its
/// radius and dwell may be left out, for the mission's defaults. The one reading of that
/// shape, for the planner protocol and the plan importer.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointInput {
    /// Longitude (degrees east).
    pub lon_deg: f64,
    /// Latitude (degrees north).
    pub lat_deg: f64,
    /// The acceptance radius (m), if given.
    pub acceptance_radius_m: Option<f64>,
    /// The dwell (s), if given.
    pub dwell_s: Option<f64>,
}

impl WaypointInput {
    /// The waypoint, with `defaults` where a value was left out (not yet validated).
    ///
    /// ```
    /// use glider_core::vehicle::{mission::WaypointDefaults, plan::WaypointInput};
    /// let w: WaypointInput = serde_json::from_str(r#"{"lon_deg": -87.5, "lat_deg": 29.4, "dwell_s": 60}"#).unwrap();
    /// let d = WaypointDefaults { acceptance_radius_m: 500.0, dwell_s: 0.0 };
    /// assert_eq!((w.with_defaults(&d).acceptance_radius_m, w.with_defaults(&d).dwell_s), (500.0, 60.0));
    /// ```
    pub fn with_defaults(self, defaults: &WaypointDefaults) -> Waypoint {
        Waypoint {
            lon_deg: self.lon_deg,
            lat_deg: self.lat_deg,
            acceptance_radius_m: self.acceptance_radius_m.unwrap_or(defaults.acceptance_radius_m),
            dwell_s: self.dwell_s.unwrap_or(defaults.dwell_s),
        }
    }
}

/// Who made a plan and how.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct PlanProvenance {
    /// Planner id (`direct`, `manual`, an external method's name, ...).
    pub planner: String,
    /// Planner version.
    pub version: String,
    /// Seed the planner was run with.
    pub seed: u64,
    /// Planner parameters.
    pub params: serde_json::Value,
}

/// The ordered waypoints for one glider.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// The glider this plan is for.
    pub glider_id: String,
    /// Waypoints in the order they are visited.
    pub waypoints: Vec<Waypoint>,
    /// Origin of the plan.
    pub provenance: PlanProvenance,
}

/// One plan per glider of the fleet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct FleetPlan {
    /// Plans, in fleet order.
    pub plans: Vec<Plan>,
}

/// Why a plan cannot be flown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// No waypoints.
    #[error("plan for glider `{glider}` has no waypoints")]
    Empty {
        /// Glider id.
        glider: String,
    },
    /// A waypoint coordinate or parameter is not finite or out of range. Messages count
    /// waypoints from 1 (the deployment), as the page's table and a pilot's list do;
    /// `index` is the position in the plan, from 0.
    #[error("plan for glider `{glider}`, waypoint {}: {reason}", index + 1)]
    BadWaypoint {
        /// Glider id.
        glider: String,
        /// Waypoint index.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A waypoint lies on land, in a no-go zone, or off the grid.
    #[error("plan for glider `{glider}`, waypoint {} at ({lon_deg:.5}, {lat_deg:.5}) is {class}", index + 1)]
    WaypointNotInOcean {
        /// Glider id.
        glider: String,
        /// Waypoint index.
        index: usize,
        /// Longitude (degrees).
        lon_deg: f64,
        /// Latitude (degrees).
        lat_deg: f64,
        /// `on land`, ``in the no-go zone `name` ``, or `outside the mission grid`.
        class: String,
    },
    /// The straight leg between two waypoints crosses land or a no-go zone.
    #[error("plan for glider `{glider}`: the leg from waypoint {} to {} crosses {class} near ({lon_deg:.5}, {lat_deg:.5})", leg + 1, leg + 2)]
    LegBlocked {
        /// Glider id.
        glider: String,
        /// Index of the leg's first waypoint.
        leg: usize,
        /// Where the leg first leaves open water (degrees).
        lon_deg: f64,
        /// Where the leg first leaves open water (degrees).
        lat_deg: f64,
        /// `land`, ``the no-go zone `name` ``, or `the grid edge`.
        class: String,
    },
    /// The fleet plan does not match the fleet.
    #[error("fleet plan: {0}")]
    FleetMismatch(String),
}

impl PlanError {
    /// Whether the plan was refused for where it goes (a waypoint or a straight leg on land,
    /// in a no-go zone or off the grid), which a planner that routes around them can mend;
    /// the page says so by this, not by the message's words.
    pub fn is_crossing(&self) -> bool {
        matches!(self, Self::WaypointNotInOcean { .. } | Self::LegBlocked { .. })
    }
}

/// What blocks a point, naming the no-go zone so the user knows which polygon to move.
fn blocked(class: PointClass, masks: &OperationalMasks) -> Option<String> {
    match class {
        PointClass::Land => Some("land".to_owned()),
        PointClass::NoGo(k) => Some(match masks.spec().no_go.get(k) {
            Some(z) => format!("the no-go zone `{}`", z.name),
            None => "a no-go zone".to_owned(),
        }),
        PointClass::OutOfDomain => Some("the grid edge".to_owned()),
        PointClass::Ocean | PointClass::Shallow => None,
    }
}

impl Plan {
    /// Checks each waypoint's acceptance radius (positive, at most
    /// [`ceilings::ACCEPTANCE_RADIUS_M`](crate::vehicle::mission::ceilings::ACCEPTANCE_RADIUS_M))
    /// and dwell (zero or more): what is checked even when the land and no-go check is off.
    pub fn check_values(&self) -> Result<(), PlanError> {
        let glider = || self.glider_id.clone();
        for (index, w) in self.waypoints.iter().enumerate() {
            if !(w.acceptance_radius_m.is_finite() && w.acceptance_radius_m > 0.0) {
                return Err(PlanError::BadWaypoint {
                    glider: glider(),
                    index,
                    reason: format!("acceptance_radius_m = {} must be positive", w.acceptance_radius_m),
                });
            }
            if w.acceptance_radius_m > crate::vehicle::mission::ceilings::ACCEPTANCE_RADIUS_M {
                return Err(PlanError::BadWaypoint {
                    glider: glider(),
                    index,
                    reason: format!(
                        "acceptance_radius_m = {} {}",
                        crate::vehicle::mission::given(w.acceptance_radius_m),
                        crate::vehicle::mission::radius_too_large()
                    ),
                });
            }
            if !(w.dwell_s.is_finite() && w.dwell_s >= 0.0) {
                return Err(PlanError::BadWaypoint {
                    glider: glider(),
                    index,
                    reason: format!("dwell_s = {} must be ≥ 0", w.dwell_s),
                });
            }
        }
        Ok(())
    }

    /// Checks coordinates, parameters, and that waypoints and straight legs stay in water
    /// (shallow water is allowed: it is a planning cost, not a wall). Legs are sampled
    /// every 100 m or at a quarter of a grid cell, whichever is finer.
    pub fn validate(&self, bathy: &Bathymetry, masks: &OperationalMasks) -> Result<(), PlanError> {
        let glider = || self.glider_id.clone();
        if self.waypoints.is_empty() {
            return Err(PlanError::Empty { glider: glider() });
        }
        self.check_values()?;
        let mut points: Vec<LonLat> = Vec::with_capacity(self.waypoints.len());
        for (index, w) in self.waypoints.iter().enumerate() {
            let p = w.point().to_lonlat("waypoint").map_err(|e| PlanError::BadWaypoint {
                glider: glider(),
                index,
                reason: e.to_string(),
            })?;
            if let Some(class) = blocked(masks.classify(bathy, p), masks) {
                return Err(PlanError::WaypointNotInOcean {
                    glider: glider(),
                    index,
                    lon_deg: w.lon_deg,
                    lat_deg: w.lat_deg,
                    class: match class.as_str() {
                        "land" => "on land".to_owned(),
                        "the grid edge" => "outside the mission grid".to_owned(),
                        zone => format!("in {zone}"),
                    },
                });
            }
            points.push(p);
        }
        let g = bathy.geometry();
        let cell_m = 0.25 * 111_000.0 * g.lat.step.min(g.lon.step);
        let spacing_m = cell_m.min(100.0);
        for (leg, pair) in points.windows(2).enumerate() {
            if let Some((p, class)) = first_blocked_on_leg(pair[0], pair[1], spacing_m, bathy, masks) {
                let q = p.to_geo();
                return Err(PlanError::LegBlocked {
                    glider: glider(),
                    leg,
                    lon_deg: q.lon_deg,
                    lat_deg: q.lat_deg,
                    class,
                });
            }
        }
        Ok(())
    }
}

/// What a plan asks of its glider before any current helps or hinders: the route's length
/// from the deployment through every waypoint and home to the recovery point (the engine
/// homes there after the last waypoint), and the time that takes through still water at
/// the vehicle's speed, dwells included (surfacings are not counted). The
/// route's own preflight, beside [`crate::vehicle::mission::GliderPreflight`], which is
/// the straight line's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RouteBudget {
    /// Glider id.
    pub glider_id: String,
    /// Geodesic length of deployment → waypoint 1 → … → the last waypoint → recovery (km).
    pub route_km: f64,
    /// Route length / through-water speed + dwells: the no-current time of this route (h).
    pub still_water_h: f64,
    /// Horizon minus that time (h); negative when the route cannot be flown in time
    /// without help from the currents.
    pub slack_h: f64,
}

impl Plan {
    /// The budget of this plan for a glider deployed at `deployment` and recovered at
    /// `recovery`, in a mission of `horizon_s`.
    ///
    /// ```
    /// use glider_core::foundation::geo::GeoPoint;
    /// use glider_core::vehicle::mission::WaypointDefaults;
    /// use glider_core::vehicle::plan::{Plan, PlanProvenance, Waypoint};
    /// let d = WaypointDefaults { acceptance_radius_m: 500.0, dwell_s: 0.0 };
    /// let at = |lon, lat| Waypoint::at(GeoPoint::new(lon, lat), &d);
    /// let plan = Plan { glider_id: "g1".into(), waypoints: vec![at(0.0, 0.0), at(0.0, 1.0), at(1.0, 1.0)],
    ///     provenance: PlanProvenance { planner: "manual".into(), version: "1".into(), seed: 0, params: serde_json::Value::Null } };
    /// // From (0, 0): 110.574 km north along the meridian, then 111.302 km east along 1° N,
    /// // ending at the recovery point.
    /// let (start, home) = (GeoPoint::new(0.0, 0.0), GeoPoint::new(1.0, 1.0));
    /// let b = plan.budget(start, home, 0.5, 3600.0 * 200.0).unwrap();
    /// assert!((b.route_km - 221.876).abs() < 0.01, "{}", b.route_km);
    /// assert!((b.still_water_h - 221_876.0 / 0.5 / 3600.0).abs() < 0.01);
    /// assert!((b.slack_h - (200.0 - b.still_water_h)).abs() < 1e-9);
    /// // Recovered back at the start: the 156.9 km geodesic home from (1, 1) counts too.
    /// let back = plan.budget(start, start, 0.5, 3600.0 * 200.0).unwrap();
    /// assert!((back.route_km - 221.876 - 156.900).abs() < 0.01, "{}", back.route_km);
    /// ```
    pub fn budget(
        &self,
        deployment: GeoPoint,
        recovery: GeoPoint,
        speed_mps: f64,
        horizon_s: f64,
    ) -> Result<RouteBudget, PlanError> {
        let mut route_m = 0.0;
        let mut dwell_s = 0.0;
        let mut from = deployment.to_lonlat("deployment").map_err(|e| PlanError::BadWaypoint {
            glider: self.glider_id.clone(),
            index: 0,
            reason: e.to_string(),
        })?;
        for (index, w) in self.waypoints.iter().enumerate() {
            let to = w.point().to_lonlat("waypoint").map_err(|e| PlanError::BadWaypoint {
                glider: self.glider_id.clone(),
                index,
                reason: e.to_string(),
            })?;
            route_m += inverse(from, to).map(|g| g.distance_m).unwrap_or(0.0);
            dwell_s += w.dwell_s;
            from = to;
        }
        let home = recovery.to_lonlat("recovery").map_err(|e| PlanError::BadWaypoint {
            glider: self.glider_id.clone(),
            index: self.waypoints.len(),
            reason: e.to_string(),
        })?;
        route_m += inverse(from, home).map(|g| g.distance_m).unwrap_or(0.0);
        let still_water_s = route_m / speed_mps + dwell_s;
        Ok(RouteBudget {
            glider_id: self.glider_id.clone(),
            route_km: route_m / 1000.0,
            still_water_h: still_water_s / 3600.0,
            slack_h: (horizon_s - still_water_s) / 3600.0,
        })
    }
}

/// First sample along the straight (lon/lat-linear) leg that is not open water.
fn first_blocked_on_leg(
    a: LonLat,
    b: LonLat,
    spacing_m: f64,
    bathy: &Bathymetry,
    masks: &OperationalMasks,
) -> Option<(LonLat, String)> {
    let length_m = inverse(a, b).map(|g| g.distance_m).unwrap_or(0.0);
    let n = ((length_m / spacing_m).ceil() as usize).clamp(1, 1_000_000);
    (1..n).find_map(|k| {
        let f = k as f64 / n as f64;
        let p = LonLat::new(
            a.lon_rad + f * (b.lon_rad - a.lon_rad),
            a.lat_rad + f * (b.lat_rad - a.lat_rad),
        );
        blocked(masks.classify(bathy, p), masks).map(|c| (p, c))
    })
}

impl FleetPlan {
    /// [`Plan::check_values`] of every plan: what a run checks with the plan check off.
    pub fn check_values(&self) -> Result<(), PlanError> {
        self.plans.iter().try_for_each(Plan::check_values)
    }

    /// Checks there is exactly one plan per glider, in fleet order, and each is valid.
    pub fn validate(
        &self,
        mission: &MissionSpec,
        bathy: &Bathymetry,
        masks: &OperationalMasks,
    ) -> Result<(), PlanError> {
        if self.plans.len() != mission.fleet.len() {
            return Err(PlanError::FleetMismatch(format!(
                "{} plans for {} gliders",
                self.plans.len(),
                mission.fleet.len()
            )));
        }
        for (plan, glider) in self.plans.iter().zip(&mission.fleet) {
            if plan.glider_id != glider.id {
                return Err(PlanError::FleetMismatch(format!(
                    "plan for `{}` where glider `{}` was expected",
                    plan.glider_id, glider.id
                )));
            }
            plan.validate(bathy, masks)?;
        }
        Ok(())
    }
}

/// Identity of the planner that made a result.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlannerRef {
    /// Planner id.
    pub id: String,
    /// Planner version.
    pub version: String,
    /// Seed.
    pub seed: u64,
}

impl FleetPlan {
    /// The planner a given plan names: its first plan's provenance (a drawn route says
    /// `manual`, an imported one its method), or `manual` for a plan with no gliders.
    /// `glider-range run --plan` and an experiment spec's plan route both record this.
    pub fn planner_ref(&self) -> PlannerRef {
        self.plans.first().map_or_else(
            || PlannerRef {
                id: "manual".to_owned(),
                version: String::new(),
                seed: 0,
            },
            |p| PlannerRef {
                id: p.provenance.planner.clone(),
                version: p.provenance.version.clone(),
                seed: p.provenance.seed,
            },
        )
    }
}
