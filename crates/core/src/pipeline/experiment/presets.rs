//! Starting parameters for the generators the Currents and Science tabs offer, placed
//! in the mission window so that a first choice gives a feature the glider can reach.
//! Every parameter stays editable in the spec; these only fill the form.

use crate::foundation::geo::BoundingBox;
use crate::science::environment::osse::{Generators, OsseSpec};
use crate::world::currents::AnalyticCurrent;

use super::DesignError;

/// Current generators, in the order the Currents tab lists them.
pub const CURRENT_PRESETS: [&str; 6] = ["uniform", "linear-shear", "depth-shear", "eddy", "jet", "tidal"];

fn unknown(kind: &'static str, name: &str, list: &[&str]) -> DesignError {
    DesignError::UnknownPreset {
        kind,
        name: name.to_owned(),
        available: list.join(", "),
    }
}

/// The built-in science generator `name`'s preset in `domain`, seeded with `seed`
/// ([`Generators::built_in`]; a generator of your own has its own
/// [`Generator::preset`](crate::science::environment::osse::Generator::preset)).
///
/// ```
/// use glider_core::{pipeline::experiment::science_preset, foundation::geo::BoundingBox};
/// let d = BoundingBox::new(-88.0, 29.0, -87.0, 30.0).unwrap();
/// let eddy = science_preset("eddy", &d, 7).unwrap();
/// assert_eq!((eddy.generator.as_str(), eddy.params["center"]["lat_deg"].as_f64()), ("eddy", Some(29.5)));
/// assert!(science_preset("tsunami", &d, 7).is_err());
/// ```
pub fn science_preset(name: &str, domain: &BoundingBox, seed: u64) -> Result<OsseSpec, DesignError> {
    let generators = Generators::built_in();
    let g = generators.get(name).map_err(|e| DesignError::UnknownPreset {
        kind: "science",
        name: e.name,
        available: e.choices.join(", "),
    })?;
    Ok(OsseSpec {
        generator: g.name().to_owned(),
        params: g.preset_params(domain, seed),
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
    let c = domain.center();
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
