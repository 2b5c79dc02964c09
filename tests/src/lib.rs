//! Shared fixtures for the cross-crate tests: the real ETOPO5 Gulf grid, the committed
//! episode packs, and small synthetic worlds for known-answer cases.

pub mod fuzzing;

use glider_core::foundation::grid::Grid2;
use glider_core::foundation::provenance::Provenance;
use glider_core::pipeline::episode::Episode;

/// The ETOPO5 Gulf of Mexico cut (see `tests/data/PROVENANCE.md`).
pub const GOM_ETOPO5: &[u8] = include_bytes!("../data/gom_etopo5.nc");

/// Provenance note recorded for the ETOPO5 grid.
pub const GOM_ETOPO5_NOTES: &str = "ETOPO5 5-arc-minute relief, Gulf of Mexico cut of Debian ferret-datasets 7.6.0-5 etopo5.cdf (NOAA/NGDC, public domain)";

/// The Gulf bathymetry as the importer reads it, with its provenance.
pub fn gom_bathymetry() -> Bathymetry {
    glider_formats::read_bathymetry(
        "gom_etopo5.nc",
        GOM_ETOPO5.to_vec(),
        &Default::default(),
        GOM_ETOPO5_NOTES,
    )
    .expect("the committed ETOPO5 file reads")
    .bathymetry
}

/// The committed CSF pack text.
pub const CSF_PACK: &str = include_str!("../../episodes/csf/episode.json");

/// The committed DSE pack text.
pub const DSE_PACK: &str = include_str!("../../episodes/dse/episode.json");

/// The committed DSE episode.
pub fn dse() -> Episode {
    Episode::from_json(DSE_PACK).expect("the committed DSE pack loads")
}

/// The committed CSF episode.
pub fn csf() -> Episode {
    Episode::from_json(CSF_PACK).expect("the committed CSF pack loads")
}

use glider_core::foundation::geo::GeoPoint;
use glider_core::foundation::grid::{GridGeometry, RegularAxis};
use glider_core::vehicle::engine::{GliderRun, World, run_glider};
use glider_core::vehicle::mission::MissionSpec;
use glider_core::vehicle::plan::{Plan, PlanProvenance, Waypoint};
use glider_core::world::bathymetry::{Bathymetry, MaskSpec, OperationalMasks};
use glider_core::world::currents::{AnalyticCurrent, CurrentModel, CurrentSpec};

/// A synthetic world for known-answer cases: bathymetry from a function of
/// (lon_deg, lat_deg), a mask spec, and an analytic current.
pub struct Synthetic {
    /// Seabed depth grid.
    pub bathymetry: Bathymetry,
    /// Masks.
    pub masks: OperationalMasks,
    /// Currents.
    pub currents: CurrentModel,
}

impl Synthetic {
    /// A 2°×2° grid at `step_deg` around `center` with seabed `depth(lon, lat)`.
    pub fn new(center: GeoPoint, step_deg: f64, depth: impl Fn(f64, f64) -> f64, current: AnalyticCurrent) -> Self {
        let n = (2.0 / step_deg).round() as usize + 1;
        let geometry = GridGeometry {
            lon: RegularAxis::new("lon", center.lon_deg - 1.0, step_deg, n).unwrap(),
            lat: RegularAxis::new("lat", center.lat_deg - 1.0, step_deg, n).unwrap(),
        };
        let mut values = Vec::with_capacity(n * n);
        for j in 0..n {
            for i in 0..n {
                values.push(depth(geometry.lon.value(i), geometry.lat.value(j)) as f32);
            }
        }
        let grid = Grid2::new("synthetic", geometry, values).unwrap();
        Self {
            bathymetry: Bathymetry::new(grid, Provenance::generator("synthetic", &"test world")).unwrap(),
            masks: OperationalMasks::new(MaskSpec {
                shallow_threshold_m: 0.0,
                no_go: vec![],
            })
            .unwrap(),
            currents: CurrentModel::new(CurrentSpec::Analytic { field: current }).unwrap(),
        }
    }

    /// An episode around this world: a constant environment (the prior 20, the reference
    /// 21, uniform uncertainty and value) on its grid, and `mission`.
    pub fn episode(&self, mission: MissionSpec) -> Episode {
        use glider_core::foundation::grid::{Axes4, Field4, PointsAxis, SupportPolicy};
        use glider_core::science::environment::{
            Environment, Kernel, Lattice, Objective, ObjectiveKind, QcSpec, ScalarField,
        };
        use glider_core::science::reference::ReferenceField;
        let geometry = *self.bathymetry.geometry();
        let axes = Axes4 {
            time_s: PointsAxis::single(0.0),
            depth_m: PointsAxis::single(0.0),
            geometry,
        };
        let constant = |v: f64| Field4::from_fn("constant", axes.clone(), |_, _, _| v).unwrap();
        let policy = SupportPolicy::default();
        let scalar = |v: f64| ScalarField {
            field: constant(v),
            policy,
        };
        let environment = Environment::new(
            "temperature".into(),
            "degC".into(),
            ReferenceField::new(constant(21.0), policy, Provenance::generator("constant", &21.0)).unwrap(),
            scalar(20.0),
            scalar(1.0),
            scalar(0.5),
            Objective {
                kind: ObjectiveKind::Reconstruction,
                lattice: Lattice {
                    lon: geometry.lon,
                    lat: geometry.lat,
                    depths_m: vec![5.0],
                    time_s: 0.0,
                },
                kernel: Kernel {
                    horizontal_scale_m: 5000.0,
                    vertical_scale_m: 20.0,
                    time_scale_s: None,
                    prior_weight: 0.5,
                },
            },
            QcSpec {
                valid_min: -2.0,
                valid_max: 40.0,
            },
            Provenance::generator("constant", &"test environment"),
        )
        .unwrap();
        let g = geometry;
        let pack = glider_core::pipeline::episode::EpisodePack {
            format: glider_core::pipeline::episode::EPISODE_FORMAT.into(),
            id: "synthetic".into(),
            title: "synthetic test world".into(),
            description: String::new(),
            domain: glider_core::foundation::geo::BoundingBox::new(g.lon.start, g.lat.start, g.lon.end(), g.lat.end())
                .unwrap(),
            bathymetry: self.bathymetry.clone(),
            masks: self.masks.spec().clone(),
            currents: self.currents.spec().clone(),
            forecast_currents: None,
            forecast: None,
            environment,
            mission,
            segments: Default::default(),
        };
        Episode::from_pack(pack).unwrap()
    }

    /// Runs one glider of `mission` on `plan`.
    pub fn run(&self, mission: &MissionSpec, plan: &Plan) -> GliderRun {
        let world = World {
            bathymetry: &self.bathymetry,
            masks: &self.masks,
            currents: &self.currents,
            mission,
        };
        run_glider(world, &mission.fleet[0], plan).unwrap()
    }
}

/// The reference mission with a given horizon and step, tighter radii (500 m recovery,
/// 200 m acceptance) for small synthetic worlds; callers override the rest.
pub fn mission(deployment: GeoPoint, recovery: GeoPoint, horizon_s: f64, dt_s: f64) -> MissionSpec {
    let mut m = MissionSpec::reference(deployment, recovery);
    m.clock.horizon_s = horizon_s;
    m.clock.integration_dt_s = dt_s;
    m.fleet[0].recovery_radius_m = 500.0;
    m.waypoints.acceptance_radius_m = 200.0;
    m
}

/// A plan through `points` (lon, lat, acceptance radius, dwell).
pub fn plan(points: &[(f64, f64, f64, f64)]) -> Plan {
    Plan {
        glider_id: "g1".into(),
        waypoints: points
            .iter()
            .map(|&(lon_deg, lat_deg, acceptance_radius_m, dwell_s)| Waypoint {
                lon_deg,
                lat_deg,
                acceptance_radius_m,
                dwell_s,
            })
            .collect(),
        provenance: PlanProvenance {
            planner: "test".into(),
            version: "1".into(),
            seed: 0,
            params: serde_json::Value::Null,
        },
    }
}
