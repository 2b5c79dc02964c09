//! Builders of the frozen episodes. Each turns the real ETOPO5 Gulf of Mexico elevation
//! grid (`tests/data/gom_etopo5.nc`) into a complete [`EpisodePack`]: a mission window on
//! the northern Gulf shelf and slope, its depth grid resampled to 0.01°, currents frozen at
//! three times and three depths, an OSSE environment, and the reference mission (one
//! glider, 60 h, 0.42 m/s, 30 min output) between points about 75 km apart.
//! `glider-range episode build <id>` calls these; the committed packs must equal them.
//!
//! * **CSF**, cross-shelf front: from the shelf south of Pensacola (40 m) across the shelf
//!   break to the upper slope east of DeSoto Canyon (about 230 m); a meandering temperature
//!   front across the track and a front-parallel jet.
//! * **DSE**, depth-shear eddy: along the slope south of the Mississippi–Alabama shelf,
//!   from 600 m to 2000 m of water; a drifting warm-core eddy whose clockwise upper-layer
//!   flow reverses below 150 m, and its temperature anomaly as the reference.

use serde::Serialize;

use crate::foundation::geo::{BoundingBox, GeoError, GeoPoint};
use crate::foundation::grid::{Axes4, GridError, GridGeometry, PointsAxis, RegularAxis, Support, SupportPolicy};
use crate::foundation::provenance::Provenance;
use crate::pipeline::episode::{EPISODE_FORMAT, EpisodePack};
use crate::planning::segments::SegmentSpec;
use crate::science::environment::osse::{
    EddyGenerator, EddyParams, FrontGenerator, FrontParams, Generators, OsseOptions, OsseSpec, environment,
};
use crate::science::environment::{EnvironmentError, Kernel, Lattice, Objective, ObjectiveKind, QcSpec};
use crate::vehicle::mission::MissionSpec;
use crate::world::bathymetry::{Bathymetry, BathymetryError, MaskSpec};
use crate::world::currents::{AnalyticCurrent, CurrentSpec, GriddedCurrent, MaterializeError};

/// Errors building an episode.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// Unknown episode id.
    #[error("unknown episode `{0}`; available: csf, dse")]
    Unknown(String),
    /// Unknown seeded family.
    #[error("unknown family `{name}`; available: {available}")]
    UnknownFamily {
        /// The id given.
        name: String,
        /// The families there are.
        available: String,
    },
    /// A generator family's science could not be built.
    #[error("family `{family}`: {reason}")]
    Family {
        /// The family.
        family: String,
        /// What went wrong.
        reason: String,
    },
    /// The source grid does not cover the mission window.
    #[error("the bathymetry grid does not cover the {0} mission window")]
    NotCovered(&'static str),
    /// A grid could not be built.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// Bathymetry could not be built.
    #[error(transparent)]
    Bathymetry(#[from] BathymetryError),
    /// A current could not be frozen.
    #[error(transparent)]
    Currents(#[from] MaterializeError),
    /// The environment could not be built.
    #[error(transparent)]
    Environment(#[from] EnvironmentError),
    /// A coordinate was invalid.
    #[error(transparent)]
    Geo(#[from] GeoError),
}

/// Ids of the episodes that can be built.
pub const EPISODES: [&str; 2] = ["csf", "dse"];

const HORIZON_S: f64 = 60.0 * 3600.0;
const FORCING_TIMES_S: [f64; 3] = [0.0, 0.5 * HORIZON_S, HORIZON_S];

/// What distinguishes one episode from another.
struct Design {
    id: &'static str,
    title: &'static str,
    description: &'static str,
    domain: BoundingBox,
    deployment: GeoPoint,
    recovery: GeoPoint,
    current_depths_m: [f64; 3],
    /// One generator per forcing time.
    currents: [AnalyticCurrent; 3],
    science: OsseSpec,
    science_depths_m: Vec<f64>,
    lattice_depths_m: Vec<f64>,
    kernel: Kernel,
    shallow_threshold_m: f64,
}

/// Builds episode `id` from the imported Gulf bathymetry (depth positive down, with the
/// provenance the importer recorded).
pub fn build(id: &str, source: &Bathymetry) -> Result<EpisodePack, BuildError> {
    let design = match id {
        "csf" => csf(&CsfKnobs::FROZEN)?,
        "dse" => dse(&DseKnobs::FROZEN)?,
        _ => return Err(BuildError::Unknown(id.to_owned())),
    };
    assemble(design, source)
}

/// What a seeded ocean may change in the CSF design ([`crate::pipeline::families`] draws
/// them); [`CsfKnobs::FROZEN`] is the frozen episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CsfKnobs {
    /// The front's mean position across the shelf (m along its offshore direction); the jet
    /// moves with it.
    pub offset_m: f64,
    /// Front half-width (m).
    pub width_m: f64,
    /// Offshore-minus-onshore contrast.
    pub delta: f64,
    /// Meander amplitude (m) and wavelength (m).
    pub meander_amplitude_m: f64,
    pub meander_wavelength_m: f64,
    /// Factor on the jet's speed at every time, and a turn of its direction (degrees).
    pub jet_scale: f64,
    pub jet_turn_deg: f64,
    /// The front generator's seed (meander phase, the prior's errors).
    pub seed: u64,
}

impl CsfKnobs {
    pub(crate) const FROZEN: Self = Self {
        offset_m: 0.0,
        width_m: 8000.0,
        delta: 2.0,
        meander_amplitude_m: 5000.0,
        meander_wavelength_m: 50_000.0,
        jet_scale: 1.0,
        jet_turn_deg: 0.0,
        seed: 20_240_601,
    };
}

/// What a seeded ocean may change in the DSE design; [`DseKnobs::FROZEN`] is the frozen
/// episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DseKnobs {
    /// The eddy's starting centre moved east and north (m).
    pub shift_east_m: f64,
    pub shift_north_m: f64,
    /// Factor on both layers' radii, and on both layers' speeds.
    pub radius_scale: f64,
    pub speed_scale: f64,
    /// Temperature anomaly at the core.
    pub amplitude: f64,
    /// Westward drift (m/s, negative west).
    pub drift_mps: f64,
    /// The eddy generator's seed (the prior's misplacement).
    pub seed: u64,
}

impl DseKnobs {
    pub(crate) const FROZEN: Self = Self {
        shift_east_m: 0.0,
        shift_north_m: 0.0,
        radius_scale: 1.0,
        speed_scale: 1.0,
        amplitude: 2.5,
        drift_mps: -0.035,
        seed: 20_240_602,
    };
}

/// A CSF-geometry episode with `knobs` (the frozen one with [`CsfKnobs::FROZEN`]).
pub(crate) fn build_csf(knobs: &CsfKnobs, source: &Bathymetry) -> Result<EpisodePack, BuildError> {
    assemble(csf(knobs)?, source)
}

/// A DSE-geometry episode with `knobs`.
pub(crate) fn build_dse(knobs: &DseKnobs, source: &Bathymetry) -> Result<EpisodePack, BuildError> {
    assemble(dse(knobs)?, source)
}

/// The currents alone of a CSF-geometry design with `knobs`, frozen as the episode's are
/// (a forecast drawn from other knobs than the truth's).
pub(crate) fn csf_currents(knobs: &CsfKnobs) -> Result<CurrentSpec, BuildError> {
    design_currents(&csf(knobs)?)
}

/// The currents alone of a DSE-geometry design with `knobs`.
pub(crate) fn dse_currents(knobs: &DseKnobs) -> Result<CurrentSpec, BuildError> {
    design_currents(&dse(knobs)?)
}

fn design_currents(d: &Design) -> Result<CurrentSpec, BuildError> {
    Ok(CurrentSpec::Gridded {
        field: Box::new(currents_at_times(
            GridGeometry::covering(&d.domain, 0.05)?,
            &d.current_depths_m,
            &d.currents,
        )?),
    })
}

pub(crate) fn axis(name: &'static str, start: f64, step: f64, len: usize) -> Result<RegularAxis, GridError> {
    RegularAxis::new(name, start, step, len)
}

/// The evaluation lattice of a domain: 44 × 16 nodes inset 0.05° from its edges.
pub(crate) fn lattice_for(dom: &BoundingBox, depths_m: Vec<f64>, time_s: f64) -> Result<Lattice, GridError> {
    let (lon_step, lat_step) = (
        (dom.east_deg - dom.west_deg - 0.1) / 43.0,
        (dom.north_deg - dom.south_deg - 0.1) / 15.0,
    );
    Ok(Lattice {
        lon: axis("lon", dom.west_deg + 0.05, lon_step, 44)?,
        lat: axis("lat", dom.south_deg + 0.05, lat_step, 16)?,
        depths_m,
        time_s,
    })
}

#[derive(Serialize)]
struct Snapshot<'a> {
    t_s: f64,
    field: &'a AnalyticCurrent,
}

/// Freezes one analytic generator per forcing time onto shared axes.
fn currents_at_times(
    geometry: GridGeometry,
    depths_m: &[f64],
    snapshots: &[AnalyticCurrent; 3],
) -> Result<GriddedCurrent, BuildError> {
    let policy = SupportPolicy {
        time: Support::Clamp,
        depth: Support::Clamp,
        horizontal: Support::Clamp,
    };
    let axes = Axes4 {
        time_s: PointsAxis::new("time", FORCING_TIMES_S.to_vec())?,
        depth_m: PointsAxis::new("depth", depths_m.to_vec())?,
        geometry,
    };
    let (mut u, mut v) = (Vec::with_capacity(axes.cells()), Vec::with_capacity(axes.cells()));
    let mut sources = Vec::new();
    for (t, generator) in FORCING_TIMES_S.iter().zip(snapshots) {
        let slice_axes = Axes4 {
            time_s: PointsAxis::single(*t),
            ..axes.clone()
        };
        let slice = generator.materialize(slice_axes, policy)?;
        u.extend_from_slice(&slice.u_mps);
        v.extend_from_slice(&slice.v_mps);
        sources.push(Provenance::generator(
            "analytic_current",
            &Snapshot {
                t_s: *t,
                field: generator,
            },
        ));
    }
    let provenance = Provenance::derived("analytic snapshots sampled at three times and three depths", sources);
    Ok(GriddedCurrent::new(axes, u, v, policy, provenance)?)
}

fn assemble(d: Design, imported: &Bathymetry) -> Result<EpisodePack, BuildError> {
    let source = imported.provenance.clone().with_window(d.domain);
    let src = Bathymetry::new(imported.depth_m.clone(), source)?;
    let g = src.geometry();
    let dom = &d.domain;
    if g.lon.start > dom.west_deg
        || g.lon.end() < dom.east_deg
        || g.lat.start > dom.south_deg
        || g.lat.end() < dom.north_deg
    {
        return Err(BuildError::NotCovered(d.id));
    }
    let bathymetry = src.resample(GridGeometry::covering(dom, 0.01)?)?;
    let currents = currents_at_times(GridGeometry::covering(dom, 0.05)?, &d.current_depths_m, &d.currents)?;
    let env_axes = Axes4 {
        time_s: PointsAxis::new("time", FORCING_TIMES_S.to_vec())?,
        depth_m: PointsAxis::new("depth", d.science_depths_m.clone())?,
        geometry: GridGeometry::covering(dom, 0.04)?,
    };
    let objective = Objective {
        kind: ObjectiveKind::Reconstruction,
        lattice: lattice_for(dom, d.lattice_depths_m.clone(), 0.5 * HORIZON_S)?,
        kernel: d.kernel,
    };
    let qc = QcSpec {
        valid_min: -2.0,
        valid_max: 40.0,
    };
    let environment = environment(
        &Generators::built_in(),
        &d.science,
        &OsseOptions::default(),
        &bathymetry,
        env_axes,
        objective,
        qc,
        "temperature",
        "degC",
    )?;
    Ok(EpisodePack {
        format: EPISODE_FORMAT.to_owned(),
        id: d.id.to_owned(),
        title: d.title.to_owned(),
        description: d.description.to_owned(),
        domain: d.domain,
        bathymetry,
        masks: MaskSpec {
            shallow_threshold_m: d.shallow_threshold_m,
            no_go: vec![],
        },
        currents: CurrentSpec::Gridded {
            field: Box::new(currents),
        },
        forecast_currents: None,
        forecast: None,
        environment,
        mission: MissionSpec::reference(d.deployment, d.recovery),
        segments: SegmentSpec::Off {},
    })
}

fn csf(k: &CsfKnobs) -> Result<Design, BuildError> {
    let front_center = GeoPoint::new(-87.45, 29.62);
    // The jet rides on the front: moved with it along the offshore direction (160°).
    let (e, n) = crate::foundation::geo::metres_per_rad(crate::foundation::geo::rad_from_deg(front_center.lat_deg));
    let offshore = crate::foundation::geo::rad_from_deg(160.0);
    let jet_center = GeoPoint::new(
        front_center.lon_deg + crate::foundation::geo::deg_from_rad(k.offset_m * libm::sin(offshore) / e),
        front_center.lat_deg + crate::foundation::geo::deg_from_rad(k.offset_m * libm::cos(offshore) / n),
    );
    let jet = |speed: f64, dir: f64| AnalyticCurrent::Sum {
        parts: vec![
            AnalyticCurrent::Jet {
                center: jet_center,
                direction_deg: dir + k.jet_turn_deg,
                width_m: 12_000.0,
                max_speed_mps: speed * k.jet_scale,
                depth_efold_m: Some(120.0),
            },
            AnalyticCurrent::Uniform {
                u_mps: 0.02,
                v_mps: -0.03,
            },
        ],
    };
    Ok(Design {
        id: "csf",
        title: "Cross-shelf front (northern Gulf of Mexico)",
        description: "A meandering cross-shelf temperature front over real ETOPO5 bathymetry, from the shelf south of Pensacola across the shelf break to the upper slope east of DeSoto Canyon, with a front-parallel jet at three times and three depths. One glider, 60 h, 0.42 m/s.",
        domain: BoundingBox::new(-88.05, 29.10, -86.95, 30.55)?,
        deployment: GeoPoint::new(-87.25, 29.93),
        recovery: GeoPoint::new(-87.63, 29.35),
        current_depths_m: [0.0, 50.0, 150.0],
        currents: [jet(0.18, 245.0), jet(0.26, 250.0), jet(0.14, 240.0)],
        science: OsseSpec::of::<FrontGenerator>(&FrontParams {
            center: front_center,
            offshore_direction_deg: 160.0,
            offset_m: k.offset_m,
            width_m: k.width_m,
            mean: 27.0,
            delta: k.delta,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 60.0,
            meander_amplitude_m: k.meander_amplitude_m,
            meander_wavelength_m: k.meander_wavelength_m,
            meander_speed_mps: 0.05,
            sigma_floor: 0.1,
            seed: k.seed,
        }),
        science_depths_m: vec![0.0, 10.0, 25.0, 50.0, 100.0, 200.0],
        lattice_depths_m: vec![5.0, 25.0, 60.0],
        kernel: Kernel {
            horizontal_scale_m: 6000.0,
            vertical_scale_m: 20.0,
            time_scale_s: None,
            prior_weight: 0.5,
        },
        shallow_threshold_m: 20.0,
    })
}

fn dse(k: &DseKnobs) -> Result<Design, BuildError> {
    // The eddy drifts west at 0.035 m/s (3 km/day), so its centre moves with the forcing times.
    let drift = k.drift_mps;
    let center_at = |t: f64| {
        let start = GeoPoint::new(-88.02, 28.78);
        let (e, n) = crate::foundation::geo::metres_per_rad(crate::foundation::geo::rad_from_deg(start.lat_deg));
        let c0 = GeoPoint::new(
            start.lon_deg + crate::foundation::geo::deg_from_rad(k.shift_east_m / e),
            start.lat_deg + crate::foundation::geo::deg_from_rad(k.shift_north_m / n),
        );
        let (e, _) = crate::foundation::geo::metres_per_rad(crate::foundation::geo::rad_from_deg(c0.lat_deg));
        GeoPoint::new(
            c0.lon_deg + crate::foundation::geo::deg_from_rad(drift * t / e),
            c0.lat_deg,
        )
    };
    let eddy = |t: f64| AnalyticCurrent::Layered {
        upper: Box::new(AnalyticCurrent::GaussianEddy {
            center: center_at(t),
            radius_m: 25_000.0 * k.radius_scale,
            max_speed_mps: 0.35 * k.speed_scale,
            anticlockwise: false,
            depth_efold_m: Some(200.0),
        }),
        lower: Box::new(AnalyticCurrent::GaussianEddy {
            center: center_at(t),
            radius_m: 30_000.0 * k.radius_scale,
            max_speed_mps: 0.12 * k.speed_scale,
            anticlockwise: true,
            depth_efold_m: None,
        }),
        interface_depth_m: 150.0,
        transition_m: 40.0,
    };
    Ok(Design {
        id: "dse",
        title: "Depth-shear eddy (northern Gulf of Mexico slope)",
        description: "A drifting warm-core eddy on the continental slope south of the Mississippi-Alabama shelf, over real ETOPO5 bathymetry: clockwise upper-layer flow that reverses below 150 m, frozen at three times and three depths, and the eddy's temperature anomaly as the hidden reference. One glider, 60 h, 0.42 m/s.",
        domain: BoundingBox::new(-88.90, 28.45, -87.25, 29.45)?,
        deployment: GeoPoint::new(-88.45, 29.00),
        recovery: GeoPoint::new(-87.70, 28.85),
        current_depths_m: [0.0, 150.0, 400.0],
        currents: FORCING_TIMES_S.map(eddy),
        science: OsseSpec::of::<EddyGenerator>(&EddyParams {
            center: center_at(0.0),
            radius_m: 25_000.0 * k.radius_scale,
            amplitude: k.amplitude,
            mean: 28.5,
            vertical_gradient_per_m: -0.035,
            efold_depth_m: 150.0,
            drift_u_mps: drift,
            drift_v_mps: 0.0,
            sigma_floor: 0.1,
            seed: k.seed,
        }),
        science_depths_m: vec![0.0, 25.0, 50.0, 100.0, 200.0, 400.0],
        lattice_depths_m: vec![10.0, 60.0, 150.0],
        kernel: Kernel {
            horizontal_scale_m: 6000.0,
            vertical_scale_m: 30.0,
            time_scale_s: None,
            prior_weight: 0.5,
        },
        shallow_threshold_m: 20.0,
    })
}
