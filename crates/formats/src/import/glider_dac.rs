//! IOOS Glider DAC profile and trajectory files (NetCDF, DAC format v2): the glider's
//! 4D samples (time, latitude, longitude, depth or pressure) with QARTOD flags, and the
//! depth-averaged current the glider estimated (`u`, `v` at `time_uv`, `lat_uv`,
//! `lon_uv`). These are the real deployments an experiment can be compared against.
//!
//! A sample's flag is the worst of its time, latitude, longitude and depth flags;
//! QARTOD 3 (suspect), 4 (fail) and 9 (missing) are not good; 1 (pass), 2 (not
//! evaluated) and unset flags are. Depth comes from `depth`, else from `pressure` by
//! Saunders (1981): z = (1 − c1)·p − c2·p², c1 = (5.92 + 5.25·sin²φ)·10⁻³, c2 = 2.21·10⁻⁶.

use serde::Serialize;

use super::{Convention, Detected, SourceRecord};
use crate::cf::{self, ConventionError, TimeUnits};
use crate::netcdf::{Decode, NetCdf, NetCdfError, is_truncation};

/// One glider sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GliderSample {
    /// Unix seconds (UTC).
    pub t_unix_s: f64,
    /// Longitude (degrees east), NaN if not recorded.
    pub lon_deg: f64,
    /// Latitude (degrees north), NaN if not recorded.
    pub lat_deg: f64,
    /// Depth (m, positive down), NaN if not recorded.
    pub depth_m: f64,
    /// Worst QARTOD flag of time, position and depth (0 where none is set).
    pub qc_flag: u8,
}

impl GliderSample {
    /// Whether the sample passed (or was not evaluated by) QC and has a position.
    pub fn is_good(&self) -> bool {
        !matches!(self.qc_flag, 3 | 4 | 9) && self.lon_deg.is_finite() && self.lat_deg.is_finite()
    }
}

/// The glider's own estimate of the depth-averaged current over a dive.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DepthAveragedCurrent {
    /// Unix seconds (UTC).
    pub t_unix_s: f64,
    /// Longitude (degrees east).
    pub lon_deg: f64,
    /// Latitude (degrees north).
    pub lat_deg: f64,
    /// Eastward (m/s).
    pub u_mps: f64,
    /// Northward (m/s).
    pub v_mps: f64,
}

/// A glider deployment read from a DAC file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GliderDeployment {
    /// `trajectory` (glider name and deployment start).
    pub trajectory: String,
    /// Samples in file order.
    pub samples: Vec<GliderSample>,
    /// Depth-averaged current, where the file has a valid one.
    pub depth_averaged: Option<DepthAveragedCurrent>,
    /// Where it came from.
    pub provenance: glider_core::foundation::provenance::Provenance,
    /// What was detected.
    #[serde(skip)]
    pub detected: Detected,
}

/// Saunders (1981) depth (m) from pressure (dbar) at a latitude (degrees).
///
/// ```
/// // 1000 dbar at 30 N is about 990 m.
/// let z = glider_formats::import::glider_dac::depth_from_pressure_m(1000.0, 30.0);
/// assert!((z - 990.3).abs() < 0.5);
/// ```
pub fn depth_from_pressure_m(p_dbar: f64, lat_deg: f64) -> f64 {
    let s = libm::sin(lat_deg.to_radians());
    let c1 = (5.92 + 5.25 * s * s) * 1e-3;
    (1.0 - c1) * p_dbar - 2.21e-6 * p_dbar * p_dbar
}

pub(crate) fn time_units(nc: &NetCdf, var: &str) -> Result<TimeUnits, ConventionError> {
    let units = cf::units(nc, var).unwrap_or_else(|| "seconds since 1970-01-01T00:00:00Z".into());
    TimeUnits::parse(&units, nc.attr_text(var, "calendar").as_deref()).map_err(|reason| ConventionError::Time {
        file: nc.name().to_owned(),
        variable: var.to_owned(),
        reason,
    })
}

/// Reads a DAC profile or trajectory file.
pub fn import_glider_dac(nc: &NetCdf) -> Result<GliderDeployment, ConventionError> {
    let mut det = Detected::new(Convention::GliderDac);
    for v in ["time", "lat", "lon"] {
        if !nc.has_variable(v) {
            // A cut file lists only the variables before the cut: say it is cut, as
            // `inspect` does, not that it is no DAC file.
            if let Err(e) = nc.variables()
                && is_truncation(&e.to_string())
            {
                return Err(NetCdfError::Open {
                    file: nc.name().to_owned(),
                    reason: format!("the file is truncated: {e}"),
                }
                .into());
            }
            return Err(ConventionError::NotFound {
                file: nc.name().to_owned(),
                what: "glider time/lat/lon variables",
                hint: "an IOOS Glider DAC file has time, lat, lon and depth or pressure".into(),
            });
        }
    }
    let tu = time_units(nc, "time")?;
    let time = nc.read("time", None, Decode::Cf)?;
    let lat = nc.read("lat", None, Decode::Cf)?;
    let lon = nc.read("lon", None, Decode::Cf)?;
    let n = time.len();
    if lat.len() != n || lon.len() != n {
        return Err(ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: "time, lat and lon of different lengths".into(),
            reason: format!("{n}, {}, {}", lat.len(), lon.len()),
        });
    }
    let depth = if nc.has_variable("depth") {
        det.choose("depth", "depth", "DAC variable");
        nc.read("depth", None, Decode::Cf)?
    } else if nc.has_variable("pressure") {
        det.choose("depth", "pressure", "Saunders (1981) from pressure");
        let p = nc.read("pressure", None, Decode::Cf)?;
        p.iter()
            .zip(&lat)
            .map(|(&p, &la)| depth_from_pressure_m(p, if la.is_finite() { la } else { 45.0 }))
            .collect()
    } else {
        det.warnings.push("no depth or pressure; depths are missing".into());
        vec![f64::NAN; n]
    };
    let flags = |var: &str| -> Vec<f64> {
        nc.read(&format!("{var}_qc"), None, Decode::Cf)
            .ok()
            .filter(|f| f.len() == n)
            .unwrap_or_else(|| vec![f64::NAN; n])
    };
    let qc: Vec<Vec<f64>> = ["time", "lat", "lon", "depth"].iter().map(|v| flags(v)).collect();
    let mut samples = Vec::with_capacity(n);
    for k in 0..n {
        let Ok(t) = tu.to_unix_s(time[k]) else { continue };
        let flag = qc.iter().map(|f| f[k]).filter(|x| x.is_finite()).fold(0.0f64, f64::max);
        samples.push(GliderSample {
            t_unix_s: t,
            lon_deg: lon[k],
            lat_deg: lat[k],
            depth_m: depth.get(k).copied().unwrap_or(f64::NAN),
            qc_flag: flag.clamp(0.0, 255.0) as u8,
        });
    }
    let scalar = |v: &str| {
        nc.read(v, None, Decode::Cf)
            .ok()
            .and_then(|x| x.first().copied())
            .filter(|x| x.is_finite())
    };
    let depth_averaged = match (
        scalar("u"),
        scalar("v"),
        scalar("time_uv"),
        scalar("lat_uv"),
        scalar("lon_uv"),
    ) {
        (Some(u), Some(v), Some(t), Some(la), Some(lo)) => Some(DepthAveragedCurrent {
            t_unix_s: time_units(nc, "time_uv")?
                .to_unix_s(t)
                .map_err(|reason| ConventionError::Time {
                    file: nc.name().to_owned(),
                    variable: "time_uv".into(),
                    reason,
                })?,
            lon_deg: lo,
            lat_deg: la,
            u_mps: u,
            v_mps: v,
        }),
        _ => None,
    };
    let trajectory = nc
        .read_text("trajectory")
        .filter(|s| !s.is_empty())
        .or_else(|| nc.global_text("id"))
        .unwrap_or_else(|| nc.name().to_owned());
    let mut rec = SourceRecord {
        source: nc.name().to_owned(),
        sha256: Some(nc.sha256()?),
        variables: vec![
            "time".into(),
            "lat".into(),
            "lon".into(),
            det.choices.first().map_or("depth".into(), |c| c.chosen.clone()),
        ],
        ..SourceRecord::default()
    };
    rec.attribute("time", "units", cf::units(nc, "time"));
    rec.conversion("QARTOD flags of time, lat, lon and depth combined per sample (worst wins)");
    Ok(GliderDeployment {
        trajectory,
        samples,
        depth_averaged,
        provenance: rec.provenance(),
        detected: det,
    })
}
