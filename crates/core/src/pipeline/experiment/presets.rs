//! Starting parameters for the generators the Currents and Science tabs offer, placed
//! in the mission window so that a first choice gives a feature the glider can reach.
//! Every parameter stays editable in the spec; these only fill the form.

use crate::foundation::geo::{BoundingBox, GeoPoint};
use crate::science::environment::osse::{
    BathyLinkedParams, EddyParams, FrontParams, MultiscaleParams, OsseSpec, PlumeParams,
};
use crate::world::currents::AnalyticCurrent;

use super::DesignError;

/// Science generators, in the order the Science tab lists them.
pub const SCIENCE_PRESETS: [&str; 5] = ["front", "eddy", "plume", "multiscale", "bathymetry-linked"];

/// Current generators, in the order the Currents tab lists them.
pub const CURRENT_PRESETS: [&str; 6] = ["uniform", "linear-shear", "depth-shear", "eddy", "jet", "tidal"];

fn centre(d: &BoundingBox) -> GeoPoint {
    GeoPoint::new(0.5 * (d.west_deg + d.east_deg), 0.5 * (d.south_deg + d.north_deg))
}

fn unknown(kind: &'static str, name: &str, list: &[&str]) -> DesignError {
    DesignError::UnknownPreset {
        kind,
        name: name.to_owned(),
        available: list.join(", "),
    }
}

/// A science generator centred in `domain`, seeded with `seed`.
///
/// ```
/// use glider_core::{pipeline::experiment::science_preset, science::environment::osse::OsseSpec, foundation::geo::BoundingBox};
/// let d = BoundingBox::new(-88.0, 29.0, -87.0, 30.0).unwrap();
/// assert!(matches!(science_preset("eddy", &d, 7).unwrap(), OsseSpec::Eddy(p) if p.center.lat_deg == 29.5));
/// assert!(science_preset("tsunami", &d, 7).is_err());
/// ```
pub fn science_preset(name: &str, domain: &BoundingBox, seed: u64) -> Result<OsseSpec, DesignError> {
    let c = centre(domain);
    Ok(match name {
        "front" => OsseSpec::Front(FrontParams {
            center: c,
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
            seed,
        }),
        "eddy" => OsseSpec::Eddy(EddyParams {
            center: c,
            radius_m: 25_000.0,
            amplitude: 2.5,
            mean: 28.5,
            vertical_gradient_per_m: -0.035,
            efold_depth_m: 150.0,
            drift_u_mps: -0.035,
            drift_v_mps: 0.0,
            sigma_floor: 0.1,
            seed,
        }),
        "plume" => OsseSpec::Plume(PlumeParams {
            source: GeoPoint::new(c.lon_deg, 0.25 * domain.south_deg + 0.75 * domain.north_deg),
            direction_deg: 200.0,
            turn_deg_per_h: 0.2,
            length_m: 40_000.0,
            width_m: 6000.0,
            spread: 0.2,
            amplitude: -2.5,
            mean: 28.0,
            vertical_gradient_per_m: -0.03,
            thickness_m: 8.0,
            sigma_floor: 0.1,
            seed,
        }),
        "multiscale" => OsseSpec::Multiscale(MultiscaleParams {
            center: c,
            mean: 27.0,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 80.0,
            std: 0.5,
            min_wavelength_m: 5000.0,
            max_wavelength_m: 80_000.0,
            modes: 24,
            spectral_slope: 1.0,
            prior_cut_m: 30_000.0,
            drift_u_mps: 0.02,
            drift_v_mps: 0.0,
            sigma_floor: 0.05,
            seed,
        }),
        "bathymetry-linked" => OsseSpec::BathymetryLinked(BathyLinkedParams {
            isobath_m: 60.0,
            width_depth_m: 15.0,
            delta: 2.0,
            mean: 27.0,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 60.0,
            sigma_floor: 0.1,
            seed,
        }),
        other => return Err(unknown("science", other, &SCIENCE_PRESETS)),
    })
}

/// A current generator placed in `domain`.
///
/// ```
/// use glider_core::{pipeline::experiment::current_preset, world::currents::AnalyticCurrent, foundation::geo::BoundingBox};
/// let d = BoundingBox::new(-88.0, 29.0, -87.0, 30.0).unwrap();
/// assert!(matches!(current_preset("uniform", &d).unwrap(), AnalyticCurrent::Uniform { .. }));
/// ```
pub fn current_preset(name: &str, domain: &BoundingBox) -> Result<AnalyticCurrent, DesignError> {
    let c = centre(domain);
    Ok(match name {
        "uniform" => AnalyticCurrent::Uniform { u_mps: 0.1, v_mps: 0.0 },
        "linear-shear" => AnalyticCurrent::LinearShear {
            center: c,
            u0_mps: 0.0,
            du_dy_per_s: 2e-6,
        },
        "depth-shear" => AnalyticCurrent::DepthShearReversal {
            u_upper_mps: 0.15,
            v_upper_mps: 0.0,
            reversal_depth_m: 50.0,
            lower_ratio: 0.6,
            transition_m: 10.0,
        },
        "eddy" => AnalyticCurrent::GaussianEddy {
            center: c,
            radius_m: 25_000.0,
            max_speed_mps: 0.3,
            anticlockwise: false,
            depth_efold_m: Some(200.0),
        },
        "jet" => AnalyticCurrent::Jet {
            center: c,
            direction_deg: 245.0,
            width_m: 12_000.0,
            max_speed_mps: 0.25,
            depth_efold_m: Some(120.0),
        },
        "tidal" => AnalyticCurrent::Tidal {
            u_amp_mps: 0.1,
            v_amp_mps: 0.05,
            period_s: 44_712.0,
            phase_u_deg: 0.0,
            phase_v_deg: 90.0,
        },
        other => return Err(unknown("currents", other, &CURRENT_PRESETS)),
    })
}
