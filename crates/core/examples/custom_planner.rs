//! A planner defined outside `glider_core`, run through the same pipeline as the built-in
//! ones: it sees only the [`PlannerView`] (never the hidden reference), and its plan is
//! flown, observed and scored exactly as `glider-range run --planner direct` is.
//!
//! `DeepestDetour` goes from deployment to recovery through the deepest water it finds on
//! the perpendicular bisector of the straight line (within ±15 km), a crude way to keep a
//! glider off the shelf. Run it with
//!
//! ```text
//! cargo run -p glider_core --example custom_planner
//! ```
//!
//! To make it a built-in planner instead, move the type into
//! `crates/core/src/planning/planners/` and add one line to `BUILT_IN` (docs/extending.md).

use glider_core::foundation::geo::GeoPoint;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::MIN_PLAN_WATER_M;
use glider_core::planning::planners::{Direct, Planner, PlannerError, PlannerView};
use glider_core::vehicle::mission::GliderSpec;
use glider_core::vehicle::plan::{Plan, PlanProvenance, Waypoint};

/// Deployment, the deepest point on the bisector, recovery.
struct DeepestDetour {
    /// How far either side of the straight line to look (km).
    reach_km: f64,
}

impl Planner for DeepestDetour {
    fn id(&self) -> &'static str {
        "deepest-detour"
    }

    fn version(&self) -> &'static str {
        "1"
    }

    fn description(&self) -> &'static str {
        "Through the deepest water on the perpendicular bisector of the straight line."
    }

    fn plan(&self, view: &PlannerView<'_>, glider: &GliderSpec, seed: u64) -> Result<Plan, PlannerError> {
        let (a, b) = (glider.deployment, glider.recovery);
        let mid = GeoPoint::new(0.5 * (a.lon_deg + b.lon_deg), 0.5 * (a.lat_deg + b.lat_deg));
        // Degrees of longitude shrink with latitude; a local flat-earth step is enough here.
        // libm, not std, for the cosine: a plan enters the fingerprint, which must be the
        // same natively and in wasm (clippy.toml refuses the std functions).
        let km_per_deg_lat = 111.2;
        let km_per_deg_lon = km_per_deg_lat * libm::cos(mid.lat_deg.to_radians());
        let (east_km, north_km) = (
            (b.lon_deg - a.lon_deg) * km_per_deg_lon,
            (b.lat_deg - a.lat_deg) * km_per_deg_lat,
        );
        let length_km = libm::hypot(east_km, north_km);
        let (px, py) = (-north_km / length_km, east_km / length_km);
        let depth = |p: GeoPoint| {
            p.to_lonlat("candidate")
                .ok()
                .filter(|q| view.domain.contains(*q))
                .and_then(|q| view.bathymetry.depth_at(q))
        };
        let via = (-30..=30)
            .map(|k| {
                let s_km = self.reach_km * f64::from(k) / 30.0;
                GeoPoint::new(
                    mid.lon_deg + s_km * px / km_per_deg_lon,
                    mid.lat_deg + s_km * py / km_per_deg_lat,
                )
            })
            .filter_map(|p| depth(p).filter(|d| *d >= MIN_PLAN_WATER_M).map(|d| (d, p)))
            .max_by(|x, y| x.0.total_cmp(&y.0))
            .map(|(_, p)| p)
            .ok_or_else(|| PlannerError::NoRoute {
                planner: self.id().to_owned(),
                glider: glider.id.clone(),
                reason: "no point of the bisector is in water".to_owned(),
            })?;
        let defaults = &view.mission.waypoints;
        Ok(Plan {
            glider_id: glider.id.clone(),
            waypoints: vec![
                Waypoint::at(a, defaults),
                Waypoint::at(via, defaults),
                Waypoint::at(b, defaults),
            ],
            provenance: PlanProvenance {
                planner: self.id().to_owned(),
                version: self.version().to_owned(),
                seed,
                params: serde_json::json!({ "reach_km": self.reach_km }),
            },
        })
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let episode = Episode::from_json(include_str!("../../../episodes/csf/episode.json"))?;
    let planners: [&dyn Planner; 2] = [&Direct, &DeepestDetour { reach_km: 15.0 }];
    println!("planner\tdistance_km\tduration_h\trecovered\tskill\tfingerprint");
    for planner in planners {
        let result = run_planner(&episode, planner, 1, RunOptions::default())?;
        let m = &result.metrics;
        println!(
            "{}\t{:.2}\t{:.2}\t{}\t{}\t{}",
            result.planner.id,
            m.operational.executed_distance_km,
            m.operational.duration_h,
            m.operational.recovered,
            m.science.skill.map_or("-".into(), |s| format!("{s:.4}")),
            result.fingerprint
        );
    }
    Ok(())
}
