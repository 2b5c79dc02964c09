//! Seeded ocean families: the frozen CSF and DSE geometries (relief, window, deployment,
//! recovery, mission, evaluator) with an ocean the seed draws, so a benchmark over many
//! seeds measures planners over many oceans instead of flying one ocean many times. Each
//! family's draws come from the seed's generator stream
//! ([`crate::foundation::rng::Purpose::Generator`]), uniform on the ranges below, in this
//! order; `U(a, b)` is `a + (b − a)·u` with `u` the stream's next uniform deviate.
//!
//! **`csf-seeded`** (the cross-shelf front of `csf`):
//! 1. front offset across the shelf, `U(−8, 8)` km along its offshore direction (160°); the
//!    front-parallel jet moves with it;
//! 2. front half-width `U(5, 12)` km;
//! 3. contrast Δ `U(1.2, 2.8)` °C;
//! 4. meander amplitude `U(2, 8)` km and 5. wavelength `U(35, 70)` km;
//! 6. the jet's speed at every time × `U(0.7, 1.3)` and 7. its direction turned `U(−15, 15)`°;
//! 8. the front generator's seed (meander phase and the prior's errors): the stream's next
//!    `u64`.
//!
//! **`dse-seeded`** (the depth-shear eddy of `dse`):
//! 1. the eddy's starting centre moved `U(−12, 12)` km east and 2. `U(−12, 12)` km north;
//! 3. both layers' radii × `U(0.75, 1.25)`; 4. both layers' speeds × `U(0.7, 1.3)`;
//! 5. core anomaly `U(1.8, 3.2)` °C; 6. drift `U(−0.05, −0.02)` m/s (westward);
//! 7. the eddy generator's seed (the prior's misplacement): the next `u64`.
//!
//! **Forecast ≠ truth**: `csf-forecast` and `dse-forecast` are the same oceans (the same
//! draws, so seed *s* of `csf-forecast` is seed *s* of `csf-seeded`) whose planners see a
//! forecast of the currents instead of the truth the glider flies through: the same design
//! with the current's features displaced and attenuated, drawn from the seed's forecast
//! stream ([`crate::foundation::rng::Purpose::Forecast`]):
//! * CSF: the jet moved `e·U(−6, 6)` km across the shelf, its speed × `1 − e·(1 − U(0.6, 1.0))`,
//!   its direction turned a further `e·U(−20, 20)`°;
//! * DSE: the eddy's centre moved a further `e·U(−10, 10)` km east and north, its speeds ×
//!   `1 − e·(1 − U(0.6, 1.0))`, its drift changed by `e·U(−0.02, 0.02)` m/s;
//!
//! where `e` is the forecast-error level ([`DEFAULT_FORECAST_ERROR`] = 1; 0 gives a perfect
//! forecast, 2 twice the displacement and attenuation).
//!
//! The science prior is the OSSE generator's own degraded field in every family (the
//! reference stays hidden as always). [`forecast_skill`] says how good a forecast is.
//!
//! **Refreshed forecasts**: `csf-daily` and `dse-daily` are the seeded oceans whose planners
//! see forecasts made by the generic error model of [`ForecastSpec`] at
//! level `e` from the ocean's seed, issued every 24 h, each later issue delivered to
//! closed-loop planners at their next surfacing.
//!
//! **Generator families**: `{csf,dse}-{generator}` for every built-in OSSE generator
//! (`csf-plume`, `dse-multiscale`, `csf-bathymetry_linked`, …) keep the geometry's seeded
//! ocean (relief, window, mission, and the currents drawn as above) and make the science with
//! the generator, from the generator-family stream
//! ([`crate::foundation::rng::stream_for`]`(seed, Generator, 1)`): the generator's seed is
//! its first `u64`; then the preset's parameters are drawn around their preset values, in
//! sorted key order (nested objects likewise), by key: positions (`lon_deg`, `lat_deg`) `+ U(−0.1, 0.1)`°,
//! `amplitude` and `*speed_mps` `× U(0.7, 1.3)`, `*direction_deg` `+ U(−30, 30)`°, lengths
//! (`*_m` but depths) `× U(0.75, 1.25)`; then a roughness realisation (0.3 units, 2–12 km,
//! 16 modes) with the next `u64` as its seed. The reference then has structure the prior
//! lacks at scales the kernel resolves.
//!
//! The frozen episodes are the families' centre values: `csf` has offset 0, half-width 8 km,
//! Δ 2, meander 5 km × 50 km, the jet as drawn with factor 1 and no turn. A planner is given a
//! seed derived from the ocean's ([`planner_seed`]), never the ocean's own, so that it cannot
//! rebuild the truth from the family's formulas; with seeds drawn at run time
//! (`--seeds random:N`) it cannot guess them either.

use rand_chacha::rand_core::RngCore;

use crate::foundation::rng::{self, Purpose};
use crate::pipeline::episode::EpisodePack;
use crate::pipeline::experiment::{DesignError, ExperimentSpec, ScienceChoice, science_preset};
use crate::pipeline::frozen::{BuildError, CsfKnobs, DseKnobs, build_csf, build_dse, csf_currents, dse_currents};
use crate::science::environment::osse::{Generators, Roughness};
use crate::world::bathymetry::Bathymetry;
use crate::world::currents::CurrentSpec;
use crate::world::currents::ForecastSpec;

/// The forecast-error level of the forecast families unless told otherwise.
pub const DEFAULT_FORECAST_ERROR: f64 = 1.0;

/// The largest forecast error level a family takes (its knobs scale with it; 10 is ten
/// times the documented forecast's displacement and turn).
pub const MAX_FORECAST_ERROR: f64 = 10.0;

/// Whether `e` is a forecast error level a family (and `bench --forecast-error`) takes:
/// finite, 0 to [`MAX_FORECAST_ERROR`].
pub fn is_forecast_error(e: f64) -> bool {
    e.is_finite() && (0.0..=MAX_FORECAST_ERROR).contains(&e)
}

/// [`is_forecast_error`], with the reason when it is not one.
pub fn forecast_error_check(e: f64) -> Result<(), String> {
    if is_forecast_error(e) {
        Ok(())
    } else {
        Err(format!(
            "forecast error level {e} must be between 0 and {MAX_FORECAST_ERROR} (1 is the documented forecast)"
        ))
    }
}

/// Whether `family`'s planners see a forecast, so that its episode depends on the forecast
/// error level given to [`build`] (`-forecast` and `-daily`; the others ignore it).
///
/// ```
/// use glider_core::pipeline::families::takes_forecast_error;
/// assert!(takes_forecast_error("dse-forecast") && takes_forecast_error("csf-daily"));
/// assert!(!takes_forecast_error("csf-seeded") && !takes_forecast_error("csf-plume"));
/// ```
pub fn takes_forecast_error(family: &str) -> bool {
    family.ends_with("-forecast") || family.ends_with("-daily")
}

/// The seeded families, by id: each geometry with the truth as the planners' currents and
/// with a forecast.
pub const FAMILIES: [&str; 4] = ["csf-seeded", "csf-forecast", "dse-seeded", "dse-forecast"];

fn u(rng: &mut impl RngCore, a: f64, b: f64) -> f64 {
    a + (b - a) * rng::uniform(rng)
}

/// The family `family`'s episode for ocean seed `seed`, built from the imported Gulf
/// relief as the frozen episodes are; a forecast family's forecast at error level
/// `forecast_error` (ignored by the others).
pub fn build(family: &str, seed: u64, forecast_error: f64, source: &Bathymetry) -> Result<EpisodePack, BuildError> {
    // Checked for every family, so a bad level is refused in every door even where a family
    // without a forecast would not use it.
    forecast_error_check(forecast_error).map_err(|reason| BuildError::Family {
        family: family.to_owned(),
        reason,
    })?;
    let e = forecast_error;
    let mut r = rng::stream(seed, Purpose::Generator);
    let mut f = rng::stream(seed, Purpose::Forecast);
    let forecast = family.ends_with("-forecast");
    let mut pack = match family {
        "csf-seeded" | "csf-forecast" => {
            let k = CsfKnobs {
                offset_m: u(&mut r, -8000.0, 8000.0),
                width_m: u(&mut r, 5000.0, 12_000.0),
                delta: u(&mut r, 1.2, 2.8),
                meander_amplitude_m: u(&mut r, 2000.0, 8000.0),
                meander_wavelength_m: u(&mut r, 35_000.0, 70_000.0),
                jet_scale: u(&mut r, 0.7, 1.3),
                jet_turn_deg: u(&mut r, -15.0, 15.0),
                seed: r.next_u64(),
            };
            let mut pack = build_csf(&k, source)?;
            if forecast {
                let seen = CsfKnobs {
                    offset_m: k.offset_m + e * u(&mut f, -6000.0, 6000.0),
                    jet_scale: k.jet_scale * (1.0 - e * (1.0 - u(&mut f, 0.6, 1.0))),
                    jet_turn_deg: k.jet_turn_deg + e * u(&mut f, -20.0, 20.0),
                    ..k
                };
                pack.forecast_currents = Some(csf_currents(&seen)?);
            }
            pack
        }
        "dse-seeded" | "dse-forecast" => {
            let k = DseKnobs {
                shift_east_m: u(&mut r, -12_000.0, 12_000.0),
                shift_north_m: u(&mut r, -12_000.0, 12_000.0),
                radius_scale: u(&mut r, 0.75, 1.25),
                speed_scale: u(&mut r, 0.7, 1.3),
                amplitude: u(&mut r, 1.8, 3.2),
                drift_mps: u(&mut r, -0.05, -0.02),
                seed: r.next_u64(),
            };
            let mut pack = build_dse(&k, source)?;
            if forecast {
                let seen = DseKnobs {
                    shift_east_m: k.shift_east_m + e * u(&mut f, -10_000.0, 10_000.0),
                    shift_north_m: k.shift_north_m + e * u(&mut f, -10_000.0, 10_000.0),
                    speed_scale: k.speed_scale * (1.0 - e * (1.0 - u(&mut f, 0.6, 1.0))),
                    drift_mps: k.drift_mps + e * u(&mut f, -0.02, 0.02),
                    ..k
                };
                pack.forecast_currents = Some(dse_currents(&seen)?);
            }
            pack
        }
        "csf-daily" | "dse-daily" => {
            let geometry = &family[..3];
            let mut pack = build(&format!("{geometry}-seeded"), seed, 0.0, source)?;
            pack.forecast = Some(ForecastSpec {
                error: e,
                seed,
                issue_interval_s: Some(DAILY_S),
            });
            pack
        }
        other => match generator_family(other) {
            Some((geometry, generator)) => generator_pack(other, geometry, generator, seed, source)?,
            None => {
                return Err(BuildError::UnknownFamily {
                    name: other.to_owned(),
                    available: all_families().join(", "),
                });
            }
        },
    };
    pack.id = family.to_owned();
    // Not the seed: the pack travels further than the batch's own record.
    pack.title = format!("{} — a seeded ocean", pack.title);
    Ok(pack)
}

/// Standard deviation of the generator families' roughness (the variable's units).
const ROUGHNESS_STD: f64 = 0.1;

/// Seconds between the `-daily` families' forecasts.
const DAILY_S: f64 = 86_400.0;

/// Every family id: [`FAMILIES`], the two `-daily` ones, and one per OSSE generator over
/// each geometry.
pub fn all_families() -> Vec<String> {
    let mut ids: Vec<String> = FAMILIES.iter().map(|s| (*s).to_owned()).collect();
    ids.extend(["csf-daily".to_owned(), "dse-daily".to_owned()]);
    for geometry in ["csf", "dse"] {
        for g in Generators::built_in().names() {
            ids.push(format!("{geometry}-{g}"));
        }
    }
    ids
}

/// `(geometry, generator)` of a generator family id such as `csf-plume`.
fn generator_family(id: &str) -> Option<(&str, &str)> {
    let (geometry, generator) = id.split_once('-')?;
    (matches!(geometry, "csf" | "dse") && Generators::built_in().get(generator).is_ok())
        .then_some((geometry, generator))
}

/// A number, or every number inside objects and arrays, drawn around its preset by its
/// key (see the module doc).
fn jitter(key: &str, v: &mut serde_json::Value, r: &mut impl RngCore) {
    match v {
        serde_json::Value::Object(map) => {
            for (k, x) in map.iter_mut() {
                jitter(k, x, r);
            }
        }
        serde_json::Value::Number(n) => {
            let Some(x) = n.as_f64() else { return };
            let y = if key == "lon_deg" || key == "lat_deg" {
                x + u(r, -0.1, 0.1)
            } else if key == "amplitude" || key.ends_with("speed_mps") {
                x * u(r, 0.7, 1.3)
            } else if key.ends_with("direction_deg") {
                x + u(r, -30.0, 30.0)
            } else if key.ends_with("_m") && !key.contains("depth") {
                x * u(r, 0.75, 1.25)
            } else {
                return;
            };
            if let Some(n) = serde_json::Number::from_f64(y) {
                *v = serde_json::Value::Number(n);
            }
        }
        _ => {}
    }
}

/// The `{geometry}-{generator}` family's ocean `seed`: the geometry's seeded ocean (relief,
/// currents drawn as `{geometry}-seeded` draws them) with its science made by `generator`.
fn generator_pack(
    family: &str,
    geometry: &str,
    generator: &str,
    seed: u64,
    source: &Bathymetry,
) -> Result<EpisodePack, BuildError> {
    let base = build(&format!("{geometry}-seeded"), seed, 0.0, source)?;
    let failed = |e: DesignError| BuildError::Family {
        family: family.to_owned(),
        reason: e.to_string(),
    };
    let mut r = rng::stream_for(seed, Purpose::Generator, 1);
    let mut osse = science_preset(generator, &base.domain, r.next_u64()).map_err(failed)?;
    for (k, v) in osse.params.iter_mut() {
        jitter(k, v, &mut r);
    }
    let spec = ExperimentSpec {
        science: ScienceChoice::Osse {
            spec: osse,
            roughness: Some(Roughness {
                std: ROUGHNESS_STD,
                min_wavelength_m: 2000.0,
                max_wavelength_m: 12_000.0,
                modes: 16,
                seed: r.next_u64(),
            }),
        },
        ..ExperimentSpec::from_pack(&base)
    };
    spec.build(&base, source).map_err(failed)
}

/// How well `forecast` predicts `truth`, two gridded currents on the same axes: 1 − the RMS
/// of the vector error over the RMS speed of the truth, over every node (1: perfect; 0: no
/// better than still water; negative: worse). `None` unless both are gridded alike.
pub fn forecast_skill(truth: &CurrentSpec, forecast: &CurrentSpec) -> Option<f64> {
    let (CurrentSpec::Gridded { field: t }, CurrentSpec::Gridded { field: f }) = (truth, forecast) else {
        return None;
    };
    if t.axes != f.axes {
        return None;
    }
    let (mut err, mut speed) = (0.0, 0.0);
    for k in 0..t.u_mps.len() {
        let (tu, tv) = (f64::from(t.u_mps[k]), f64::from(t.v_mps[k]));
        let (du, dv) = (f64::from(f.u_mps[k]) - tu, f64::from(f.v_mps[k]) - tv);
        if du.is_finite() && dv.is_finite() {
            err += du * du + dv * dv;
            speed += tu * tu + tv * tv;
        }
    }
    (speed > 0.0).then(|| 1.0 - (err / speed).sqrt())
}

/// The seed a planner is given for ocean seed `seed`: the seed's planner stream's first
/// draw, so the ocean's seed cannot be read back from it.
///
/// ```
/// use glider_core::pipeline::families::planner_seed;
/// assert_eq!(planner_seed(7), planner_seed(7));
/// assert_ne!(planner_seed(7), 7);
/// assert!(planner_seed(7) < 1 << 63);
/// ```
pub fn planner_seed(seed: u64) -> u64 {
    rng::stream(seed, Purpose::Planner).next_u64() >> 1
}
