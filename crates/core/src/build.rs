//! Builders of the frozen episodes. Each turns a real elevation grid (the ETOPO5 Gulf of
//! Mexico cut shipped in `tests/data/`) into a complete [`EpisodePack`]: a mission window
//! on the northern Gulf shelf and slope, its resampled depth grid and masks, currents at
//! three times and three depths, the OSSE environment, and the reference mission.
//! `glider-range episode build <id>` calls these; the committed packs must equal them.

use serde::Serialize;

use crate::bathymetry::{Bathymetry, BathymetryError, MaskSpec};
use crate::currents::{AnalyticCurrent, CurrentSpec, GriddedCurrent, MaterializeError};
use crate::environment::osse::{FrontParams, front_environment};
use crate::environment::{EnvironmentError, Kernel, Lattice, Objective, ObjectiveKind, QcSpec};
use crate::episode::{EPISODE_FORMAT, EpisodePack};
use crate::geo::{BoundingBox, GeoError, GeoPoint};
use crate::grid::{Axes4, Grid2, GridError, GridGeometry, PointsAxis, RegularAxis, Support, SupportPolicy};
use crate::mission::MissionSpec;
use crate::provenance::Provenance;
use crate::segments::SegmentSpec;

/// Errors building an episode.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// Unknown episode id.
    #[error("unknown episode `{0}`; available: csf")]
    Unknown(String),
    /// The source grid does not cover the mission window.
    #[error("the elevation grid does not cover the {0} mission window")]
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
pub const EPISODES: [&str; 1] = ["csf"];

/// Builds episode `id` from the Gulf elevation grid (m, positive up) and its provenance.
pub fn build(id: &str, elevation: &Grid2, source: Provenance) -> Result<EpisodePack, BuildError> {
    match id {
        "csf" => csf(elevation, source),
        _ => Err(BuildError::Unknown(id.to_owned())),
    }
}

fn axis(name: &'static str, start: f64, step: f64, len: usize) -> Result<RegularAxis, GridError> {
    RegularAxis::new(name, start, step, len)
}

/// The mission grid: 0.01° (about 1 km) over the window.
fn mission_geometry(domain: &BoundingBox) -> Result<GridGeometry, GridError> {
    let step = 0.01;
    let nx = ((domain.east_deg - domain.west_deg) / step).round() as usize + 1;
    let ny = ((domain.north_deg - domain.south_deg) / step).round() as usize + 1;
    Ok(GridGeometry {
        lon: axis("lon", domain.west_deg, step, nx)?,
        lat: axis("lat", domain.south_deg, step, ny)?,
    })
}

fn field_geometry(domain: &BoundingBox, step: f64) -> Result<GridGeometry, GridError> {
    let nx = ((domain.east_deg - domain.west_deg) / step - 1e-9).ceil() as usize + 1;
    let ny = ((domain.north_deg - domain.south_deg) / step - 1e-9).ceil() as usize + 1;
    Ok(GridGeometry {
        lon: axis("lon", domain.west_deg, step, nx)?,
        lat: axis("lat", domain.south_deg, step, ny)?,
    })
}

/// Freezes one analytic generator per forcing time onto shared axes.
fn currents_at_times(
    geometry: GridGeometry,
    depths_m: Vec<f64>,
    snapshots: &[(f64, AnalyticCurrent)],
) -> Result<GriddedCurrent, BuildError> {
    let policy = SupportPolicy {
        time: Support::Clamp,
        depth: Support::Clamp,
        horizontal: Support::Clamp,
    };
    let times: Vec<f64> = snapshots.iter().map(|(t, _)| *t).collect();
    let axes = Axes4 {
        time_s: PointsAxis::new("time", times)?,
        depth_m: PointsAxis::new("depth", depths_m)?,
        geometry,
    };
    let (mut u, mut v) = (Vec::with_capacity(axes.cells()), Vec::with_capacity(axes.cells()));
    let mut sources = Vec::new();
    for (t, generator) in snapshots {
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
    Ok(GriddedCurrent::new(
        axes,
        u,
        v,
        policy,
        Provenance::derived("analytic snapshots sampled at three times and three depths", sources),
    )?)
}

#[derive(Serialize)]
struct Snapshot<'a> {
    t_s: f64,
    field: &'a AnalyticCurrent,
}

/// CSF — cross-shelf front, from the shelf south of Pensacola (40 m) across the shelf
/// break to the upper slope east of DeSoto Canyon (about 230 m), 75 km apart.
fn csf(elevation: &Grid2, source: Provenance) -> Result<EpisodePack, BuildError> {
    let domain = BoundingBox::new(-88.05, 29.10, -86.95, 30.55)?;
    let deployment = GeoPoint::new(-87.25, 29.93);
    let recovery = GeoPoint::new(-87.63, 29.35);
    let source = match source {
        Provenance::Source {
            source,
            variable,
            sha256,
            notes,
            ..
        } => Provenance::Source {
            source,
            variable,
            window: Some(domain),
            sha256,
            notes,
        },
        other => other,
    };
    let src = Bathymetry::from_elevation(elevation.clone(), source)?;
    let g = src.geometry();
    if g.lon.start > domain.west_deg
        || g.lon.end() < domain.east_deg
        || g.lat.start > domain.south_deg
        || g.lat.end() < domain.north_deg
    {
        return Err(BuildError::NotCovered("csf"));
    }
    let bathymetry = src.resample(mission_geometry(&domain)?)?;
    let front_center = GeoPoint::new(-87.45, 29.62);
    let jet = |speed: f64, dir: f64| AnalyticCurrent::Sum {
        parts: vec![
            AnalyticCurrent::Jet {
                center: front_center,
                direction_deg: dir,
                width_m: 12_000.0,
                max_speed_mps: speed,
                depth_efold_m: Some(120.0),
            },
            AnalyticCurrent::Uniform {
                u_mps: 0.02,
                v_mps: -0.03,
            },
        ],
    };
    let currents = currents_at_times(
        field_geometry(&domain, 0.05)?,
        vec![0.0, 50.0, 150.0],
        &[
            (0.0, jet(0.18, 245.0)),
            (108_000.0, jet(0.26, 250.0)),
            (216_000.0, jet(0.14, 240.0)),
        ],
    )?;
    let env_axes = Axes4 {
        time_s: PointsAxis::new("time", vec![0.0, 108_000.0, 216_000.0])?,
        depth_m: PointsAxis::new("depth", vec![0.0, 10.0, 25.0, 50.0, 100.0, 200.0])?,
        geometry: field_geometry(&domain, 0.04)?,
    };
    let objective = Objective {
        kind: ObjectiveKind::Reconstruction,
        lattice: Lattice {
            lon: axis("lon", -88.00, 0.024, 44)?,
            lat: axis("lat", 29.15, 0.065, 16)?,
            depths_m: vec![5.0, 25.0, 60.0],
            time_s: 108_000.0,
        },
        kernel: Kernel {
            horizontal_scale_m: 6000.0,
            vertical_scale_m: 20.0,
            time_scale_s: None,
            prior_weight: 0.5,
        },
    };
    let front = FrontParams {
        center: front_center,
        offshore_direction_deg: 160.0,
        offset_m: 0.0,
        width_m: 8000.0,
        mean: 27.0,
        delta: 2.0,
        vertical_gradient_per_m: -0.04,
        efold_depth_m: 60.0,
        meander_amplitude_m: 5000.0,
        meander_wavelength_m: 50_000.0,
        meander_speed_mps: 0.05,
        sigma_floor: 0.1,
        seed: 20_240_601,
    };
    let environment = front_environment(
        &front,
        env_axes,
        objective,
        QcSpec {
            valid_min: -2.0,
            valid_max: 40.0,
        },
        "temperature",
        "degC",
    )?;
    Ok(EpisodePack {
        format: EPISODE_FORMAT.to_owned(),
        id: "csf".to_owned(),
        title: "Cross-shelf front (northern Gulf of Mexico)".to_owned(),
        description: "A meandering cross-shelf temperature front over real ETOPO5 bathymetry, from the shelf south of Pensacola across the shelf break to the upper slope east of DeSoto Canyon, with a front-parallel jet at three times and three depths. One glider, 60 h, 0.42 m/s.".to_owned(),
        domain,
        bathymetry,
        masks: MaskSpec { shallow_threshold_m: 20.0, no_go: vec![] },
        currents: CurrentSpec::Gridded { field: Box::new(currents) },
        environment,
        mission: MissionSpec::reference(deployment, recovery),
        segments: SegmentSpec::Off,
    })
}
