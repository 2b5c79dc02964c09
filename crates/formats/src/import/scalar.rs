//! Scalar environment fields on regular grids (temperature, salinity, chlorophyll,
//! oxygen; CF, HYCOM `water_temp`/`salinity`, Copernicus `thetao`/`so`, ROMS-style names on
//! a regular grid) to the core's [`Field4`], the form of an episode's reference and prior.
//! Axes, windows and times are handled as for currents (the private `import::gridded`
//! module); units are converted to the ones the episode's environment declares (kelvin to
//! degrees Celsius; the spellings of practical salinity), or refused with the units found. Masked values
//! stay missing: the evaluator skips them, it does not read them as zero.
//!
//! Curvilinear model grids are refused by name here; regrid them first (the current
//! importers regrid velocities only).

use glider_core::foundation::grid::Field4;
use glider_core::foundation::provenance::Provenance;

use super::checks::refuse_unstructured;
use super::gridded::{Regular, read_regular};
use super::request::ImportRequest;
use super::{Convention, Detected, Overrides};
use crate::cf::{self, ConventionError};
use crate::netcdf::NetCdf;

/// A scalar field read from a file, with what was detected.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedScalar {
    /// The values on (time, depth, lat, lon).
    pub field: Field4,
    /// Their units after conversion.
    pub units: String,
    /// Where they came from and what was done.
    pub provenance: Provenance,
    /// Convention, variable, axes and reasons.
    pub detected: Detected,
}

const STANDARD_NAMES: [&str; 8] = [
    "sea_water_temperature",
    "sea_water_potential_temperature",
    "sea_water_conservative_temperature",
    "sea_water_salinity",
    "sea_water_practical_salinity",
    "mass_concentration_of_chlorophyll_a_in_sea_water",
    "mole_concentration_of_dissolved_molecular_oxygen_in_sea_water",
    "sea_surface_temperature",
];

/// Names models use without standard names: HYCOM, Copernicus, ROMS, generic.
const NAMES: [(&str, Convention); 9] = [
    ("water_temp", Convention::Hycom),
    ("salinity", Convention::Hycom),
    ("thetao", Convention::Copernicus),
    ("so", Convention::Copernicus),
    ("temp", Convention::Roms),
    ("salt", Convention::Roms),
    ("temperature", Convention::Cf),
    ("chlor_a", Convention::Cf),
    ("o2", Convention::Cf),
];

/// A spelling of units reduced to one name per quantity, where it is one we convert.
fn canonical_units(u: &str) -> String {
    let t = u.trim();
    match t.to_ascii_lowercase().as_str() {
        "degc" | "deg_c" | "degrees_c" | "degree_c" | "degrees_celsius" | "degree_celsius" | "celsius" | "°c" => {
            "degC".into()
        }
        "k" | "kelvin" | "degrees_k" | "degree_k" => "K".into(),
        "psu" | "pss-78" | "pss78" | "1e-3" | "0.001" | "1" | "practical_salinity_unit" => "psu".into(),
        _ => t.to_owned(),
    }
}

fn pick(nc: &NetCdf, ov: &Overrides, det: &mut Detected) -> Result<String, ConventionError> {
    if let Some(v) = &ov.variable {
        nc.variable_info(v)?;
        det.choose("variable", v, "override");
        return Ok(v.clone());
    }
    let vars = nc.variables()?;
    for sn in STANDARD_NAMES {
        if let Some(v) = vars
            .iter()
            .find(|v| cf::standard_name(nc, &v.path).as_deref() == Some(sn))
        {
            det.choose("variable", &v.path, format!("standard_name {sn}"));
            return Ok(v.path.clone());
        }
    }
    for (name, conv) in NAMES {
        if nc.has_variable(name) {
            det.convention = conv;
            det.choose("variable", name, format!("name `{name}` ({conv:?})"));
            return Ok(name.to_owned());
        }
    }
    Err(ConventionError::NotFound {
        file: nc.name().to_owned(),
        what: "a scalar ocean variable",
        hint: "name it with `variable`, or give it a standard_name such as sea_water_temperature".into(),
    })
}

/// Reads a scalar field for the request, in `want_units` where given (the episode
/// environment's units), else in the file's own.
pub fn import_scalar(
    nc: &NetCdf,
    req: &ImportRequest,
    ov: &Overrides,
    want_units: Option<&str>,
) -> Result<ImportedScalar, ConventionError> {
    refuse_unstructured(nc)?;
    for (coord, grid) in [
        ("lon_rho", "ROMS/CROCO staggered grid"),
        ("nav_lon", "NEMO curvilinear grid"),
    ] {
        if nc.has_variable(coord) {
            return Err(ConventionError::Unsupported {
                file: nc.name().to_owned(),
                construct: format!("a scalar field on a {grid}"),
                reason: "only regular lon/lat grids are imported as environment fields; regrid it first".into(),
            });
        }
    }
    let mut det = Detected::new(ov.convention.unwrap_or(Convention::Cf));
    let var = pick(nc, ov, &mut det)?;
    let mut out_units = String::new();
    let mut rule = |v: &str, units: Option<&str>, det: &mut Detected| {
        let have = units.map(canonical_units);
        let (scale, offset, conversion, result) = match (have.as_deref(), want_units.map(canonical_units)) {
            (None, Some(w)) => {
                det.warnings.push(format!("`{v}` has no units; read as {w}"));
                (1.0, 0.0, None, w)
            }
            (None, None) => {
                det.warnings.push(format!("`{v}` has no units"));
                (1.0, 0.0, None, String::new())
            }
            (Some(h), None) => (1.0, 0.0, None, h.to_owned()),
            (Some(h), Some(w)) if h == w => (1.0, 0.0, None, w),
            (Some("K"), Some(w)) if w == "degC" => (1.0, -273.15, Some(format!("`{v}` kelvin to degC")), w),
            (Some("degC"), Some(w)) if w == "K" => (1.0, 273.15, Some(format!("`{v}` degC to kelvin")), w),
            (Some(h), Some(_)) => {
                return Err(ConventionError::Units {
                    file: nc.name().to_owned(),
                    variable: v.to_owned(),
                    units: h.to_owned(),
                    expected: "the episode environment's units (degC or K for temperature, psu for salinity)",
                });
            }
        };
        out_units = result;
        Ok((scale, offset, conversion))
    };
    let Regular { axes, values, rec } = read_regular(
        nc,
        std::slice::from_ref(&var),
        req,
        ov,
        &mut det,
        "the field",
        &mut rule,
    )?;
    let values = values.into_iter().next().unwrap_or_default();
    if values.iter().all(|x| x.is_nan()) {
        return Err(ConventionError::AllFill {
            file: nc.name().to_owned(),
            variable: var,
        });
    }
    let field = Field4::new(&var, axes, values).map_err(|e| ConventionError::Unsupported {
        file: nc.name().to_owned(),
        construct: "the field's grid".into(),
        reason: e.to_string(),
    })?;
    Ok(ImportedScalar {
        field,
        units: out_units,
        provenance: rec.provenance(),
        detected: det,
    })
}

/// A planner-visible role read from its own file, besides the reference and the prior.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SideRole {
    /// The prior's uncertainty, a standard deviation in the environment's units (kelvin and
    /// degrees Celsius are the same scale for a spread: never offset).
    Uncertainty,
    /// Where measuring helps most, a 0–1 score with no units.
    SamplingValue,
}

impl SideRole {
    /// The variable names tried, in order, when none is given.
    pub fn names(self) -> &'static [&'static str] {
        match self {
            SideRole::Uncertainty => &["uncertainty", "sigma", "std", "error"],
            SideRole::SamplingValue => &["sampling_value", "value", "weight"],
        }
    }
}

/// Reads `role`'s field: the variable `ov.variable` names, else the first of
/// [`SideRole::names`] the file has (a temperature is never taken for an uncertainty by
/// detection). An uncertainty in other units than `env_units` is refused.
pub fn import_side_role(
    nc: &NetCdf,
    req: &ImportRequest,
    ov: &Overrides,
    role: SideRole,
    env_units: &str,
) -> Result<ImportedScalar, ConventionError> {
    let variable = match &ov.variable {
        Some(v) => v.clone(),
        None => role
            .names()
            .iter()
            .find(|n| nc.has_variable(n))
            .map(|n| (*n).to_owned())
            .ok_or_else(|| ConventionError::NotFound {
                file: nc.name().to_owned(),
                what: if role == SideRole::Uncertainty {
                    "an uncertainty variable"
                } else {
                    "a sampling-value variable"
                },
                hint: format!("name it with `variable`, or call it one of {}", role.names().join(", ")),
            })?,
    };
    let ov = Overrides {
        variable: Some(variable.clone()),
        ..ov.clone()
    };
    let s = import_scalar(nc, req, &ov, None)?;
    let (got, want) = (canonical_units(&s.units), canonical_units(env_units));
    let same_scale = got == want || matches!((got.as_str(), want.as_str()), ("K", "degC") | ("degC", "K"));
    if role == SideRole::Uncertainty && !s.units.is_empty() && !same_scale {
        return Err(ConventionError::Units {
            file: nc.name().to_owned(),
            variable,
            units: s.units,
            expected: "the environment's units (a spread in K is the same as in degC)",
        });
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::canonical_units;

    #[test]
    fn unit_spellings_reduce_to_one_name() {
        for u in ["degC", "degrees_C", "Celsius", "degree_Celsius"] {
            assert_eq!(canonical_units(u), "degC", "{u}");
        }
        assert_eq!(canonical_units("Kelvin"), "K");
        assert_eq!(canonical_units("1e-3"), "psu");
        assert_eq!(canonical_units("mg m-3"), "mg m-3");
    }
}
