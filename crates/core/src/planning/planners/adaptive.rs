//! `adaptive-science`, the closed-loop baseline: at every surfacing it updates its own
//! estimate of what is still unknown from the observations the gliders have reported,
//! with the evaluator's kernel, and steers toward the highest remaining uncertainty ×
//! sampling value it can still visit and get home from.
//!
//! Candidates are the mission-grid cells on a coarse stride (at most [`CANDIDATES_PER_AXIS`]
//! per axis) that are open water deep enough to dive, inside the glider's segment. A
//! candidate's worth is the mean of σ·V over the evaluation lattice's depths above its
//! seabed, at the analysis time, times the fraction of the prior the kernel update would
//! keep there: `r(x) = λ / (λ + Σᵢ wᵢ(x))` with λ the kernel's prior weight and wᵢ the
//! Gaussian weight of observation i (horizontal, vertical averaged over those depths, and
//! time), exactly the evaluator's weights. Observations from every glider of the fleet
//! count, each once, as they are reported at surfacings; nothing reads the reference.
//!
//! A candidate is eligible when it is at least one dive's distance away (the glider would
//! reach a nearer one before it surfaced again), the straight legs there and on to recovery
//! stay in open water, and those legs fit in [`TIME_MARGIN`] of the time left at the
//! through-water speed (the rest is kept for currents). With none eligible the glider heads
//! for recovery. Why our own: no crate plans glider sampling; this is the plainest method
//! the contract allows, so closed-loop methods have a transparent baseline.

use super::{Planner, PlannerError, PlannerView};
use crate::foundation::geo::{GeoPoint, LonLat, local_offset_m};
use crate::planning::MIN_PLAN_WATER_M;
use crate::planning::replan::{Replanner, Reply, Surfacing};
use crate::vehicle::mission::GliderSpec;
use crate::vehicle::plan::{Plan, PlanProvenance, Waypoint};
use crate::world::bathymetry::PointClass;

/// Candidates per grid axis, at most.
pub const CANDIDATES_PER_AXIS: usize = 24;
/// Share of the time left the legs to a candidate and on to recovery may take.
pub const TIME_MARGIN: f64 = 0.8;
/// Eligible candidates whose legs are checked against the masks per decision, best first.
const LEG_CHECKS: usize = 12;

/// The closed-loop uncertainty-seeking baseline.
#[derive(Debug, Clone, Copy, Default)]
pub struct AdaptiveScience;

struct Candidate {
    p: LonLat,
    /// Mean σ·V over the lattice depths above the seabed.
    worth: f64,
    /// How many lattice depths (from the top) lie above the seabed.
    depths: usize,
    /// Σ of kernel weights of the observations counted so far.
    weight: f64,
}

/// One glider's candidates and what it may do.
struct Chooser {
    glider_id: String,
    recovery: LonLat,
    speed_mps: f64,
    min_leg_m: f64,
    candidates: Vec<Candidate>,
}

fn gauss(d: f64, scale: f64) -> f64 {
    libm::exp(-0.5 * (d / scale) * (d / scale))
}

impl Chooser {
    fn new(view: &PlannerView<'_>, glider: &GliderSpec) -> Option<Self> {
        let g = *view.bathymetry.geometry();
        let allowed = view.allowed_for(&glider.id);
        let lattice = &view.objective.lattice;
        let stride = |n: usize| n.div_ceil(CANDIDATES_PER_AXIS).max(1);
        let (si, sj) = (stride(g.lon.len), stride(g.lat.len));
        let min_water = glider.dive.min_altitude_m + MIN_PLAN_WATER_M;
        let mut candidates = Vec::new();
        for j in (sj / 2..g.lat.len).step_by(sj) {
            for i in (si / 2..g.lon.len).step_by(si) {
                let cell = j * g.lon.len + i;
                let Ok(p) = g.node(i, j).to_lonlat("candidate") else {
                    continue;
                };
                let seabed = view.bathymetry.depth_at(p);
                let open = matches!(
                    view.masks.classify_depth(p, seabed),
                    PointClass::Ocean | PointClass::Shallow
                );
                if !open || seabed.is_none_or(|d| d < min_water) || allowed.is_some_and(|a| !a[cell]) {
                    continue;
                }
                let seabed = seabed.unwrap_or(0.0);
                let values: Vec<f64> = lattice
                    .depths_m
                    .iter()
                    .take_while(|&&z| z < seabed)
                    .filter_map(|&z| {
                        let s = view.uncertainty.sample(p, z, lattice.time_s).ok()?;
                        let v = view.sampling_value.sample(p, z, lattice.time_s).ok()?;
                        Some(s * v)
                    })
                    .collect();
                if values.is_empty() {
                    continue;
                }
                candidates.push(Candidate {
                    p,
                    worth: values.iter().sum::<f64>() / values.len() as f64,
                    depths: values.len(),
                    weight: 0.0,
                });
            }
        }
        Some(Self {
            glider_id: glider.id.clone(),
            recovery: glider.recovery.to_lonlat("recovery").ok()?,
            speed_mps: glider.vehicle.speed_mps,
            min_leg_m: glider.vehicle.speed_mps * glider.dive.surface_interval_s,
            candidates,
        })
    }

    /// Counts observations into every candidate's kernel weight.
    fn count(&mut self, view: &PlannerView<'_>, obs: &[(LonLat, f64, f64)]) {
        let k = view.objective.kernel;
        let lattice = &view.objective.lattice;
        let reach_m = 4.0 * k.horizontal_scale_m;
        for &(p, depth_m, t_s) in obs {
            let wt = k.time_scale_s.map_or(1.0, |lt| gauss(t_s - lattice.time_s, lt));
            // Vertical weights at each lattice depth, as running means from the top.
            let mut mean_wz = Vec::with_capacity(lattice.depths_m.len());
            let mut sum = 0.0;
            for (n, &z) in lattice.depths_m.iter().enumerate() {
                sum += gauss(z - depth_m, k.vertical_scale_m);
                mean_wz.push(sum / (n + 1) as f64);
            }
            for c in &mut self.candidates {
                let (dx, dy) = local_offset_m(c.p, p);
                if dx.abs() > reach_m || dy.abs() > reach_m {
                    continue;
                }
                let wh = gauss(dx, k.horizontal_scale_m) * gauss(dy, k.horizontal_scale_m);
                c.weight += wt * wh * mean_wz[c.depths - 1];
            }
        }
    }

    /// The best eligible candidate from `from` with `time_left_s`, or `None`.
    fn choose(&self, view: &PlannerView<'_>, from: LonLat, time_left_s: f64) -> Option<GeoPoint> {
        let prior_weight = view.objective.kernel.prior_weight;
        let budget_m = TIME_MARGIN * self.speed_mps * time_left_s;
        let dist = |a: LonLat, b: LonLat| {
            let (x, y) = local_offset_m(a, b);
            (x * x + y * y).sqrt()
        };
        let mut ranked: Vec<(f64, &Candidate)> = self
            .candidates
            .iter()
            .filter(|c| {
                let out = dist(from, c.p);
                out >= self.min_leg_m && out + dist(c.p, self.recovery) <= budget_m
            })
            .map(|c| (c.worth * prior_weight / (prior_weight + c.weight), c))
            .collect();
        ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
        let defaults = &view.mission.waypoints;
        ranked.into_iter().take(LEG_CHECKS).find_map(|(_, c)| {
            let w = |p: LonLat| Waypoint::at(p.to_geo(), defaults);
            let probe = Plan {
                glider_id: self.glider_id.clone(),
                waypoints: vec![w(from), w(c.p), w(self.recovery)],
                provenance: provenance(0),
            };
            probe
                .validate(view.bathymetry, view.masks)
                .is_ok()
                .then(|| c.p.to_geo())
        })
    }
}

fn provenance(seed: u64) -> PlanProvenance {
    PlanProvenance {
        planner: AdaptiveScience.id().to_owned(),
        version: AdaptiveScience.version().to_owned(),
        seed,
        params: serde_json::json!({ "candidates_per_axis": CANDIDATES_PER_AXIS, "time_margin": TIME_MARGIN }),
    }
}

impl Planner for AdaptiveScience {
    fn id(&self) -> &'static str {
        "adaptive-science"
    }

    fn version(&self) -> &'static str {
        "1"
    }

    fn description(&self) -> &'static str {
        "Closed loop: at every surfacing, heads for the most uncertain, most valuable water its observations have not yet covered, leaving time to reach recovery."
    }

    fn plan(&self, view: &PlannerView<'_>, glider: &GliderSpec, seed: u64) -> Result<Plan, PlannerError> {
        let defaults = &view.mission.waypoints;
        let start = Waypoint::at(glider.deployment, defaults);
        let first = Chooser::new(view, glider).and_then(|c| {
            let from = glider.deployment.to_lonlat("deployment").ok()?;
            c.choose(view, from, view.mission.clock.horizon_s)
        });
        Ok(Plan {
            glider_id: glider.id.clone(),
            waypoints: vec![start, Waypoint::at(first.unwrap_or(glider.recovery), defaults)],
            provenance: provenance(seed),
        })
    }

    fn replanner<'a>(&self, view: &PlannerView<'a>, _seed: u64) -> Option<Box<dyn Replanner + 'a>> {
        Some(Box::new(AdaptiveReplanner {
            view: *view,
            choosers: view.mission.fleet.iter().map(|g| Chooser::new(view, g)).collect(),
            counted: vec![0; view.mission.fleet.len()],
        }))
    }
}

struct AdaptiveReplanner<'a> {
    view: PlannerView<'a>,
    choosers: Vec<Option<Chooser>>,
    /// Observations of each glider already counted.
    counted: Vec<usize>,
}

impl Replanner for AdaptiveReplanner<'_> {
    fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
        let k = s.glider_index;
        let o = &s.observations;
        let fresh: Vec<(LonLat, f64, f64)> = (self.counted[k]..o.len())
            .filter_map(|i| {
                let p = GeoPoint::new(o.lon_deg[i], o.lat_deg[i])
                    .to_lonlat("observation")
                    .ok()?;
                Some((p, o.depth_m[i], o.t_s[i]))
            })
            .collect();
        self.counted[k] = o.len();
        // Every glider's chooser learns from every glider's reports.
        for c in self.choosers.iter_mut().flatten() {
            c.count(&self.view, &fresh);
        }
        let Some(chooser) = self.choosers.get(k).and_then(Option::as_ref) else {
            return Some(Reply::Keep);
        };
        let from = GeoPoint::new(s.fix.fix.lon_deg, s.fix.fix.lat_deg)
            .to_lonlat("fix")
            .ok()?;
        let defaults = &self.view.mission.waypoints;
        Some(match chooser.choose(&self.view, from, s.time_left_s) {
            Some(p) => {
                let active = s.fix.waypoints.get(s.fix.active_waypoint);
                if active.is_some_and(|w| w.lon_deg == p.lon_deg && w.lat_deg == p.lat_deg) {
                    Reply::Keep
                } else {
                    Reply::Replace(vec![Waypoint::at(p, defaults)])
                }
            }
            None if s.fix.active_waypoint >= s.fix.waypoints.len() => Reply::Keep,
            None => Reply::Replace(Vec::new()),
        })
    }
}
