//! Forecasts of the currents: what planners see when the experiment says the ocean they
//! plan on is a forecast, not the truth the glider flies through. A [`ForecastSpec`] makes
//! forecasts from the truth by one documented error model, issued at the start and, when
//! asked, again every `issue_interval_s`; closed-loop planners receive each new issue at
//! their next surfacing.
//!
//! **The error model.** Issue *k* is made at `t_k = k·Δ` (`t_0 = 0`). Its draws come from
//! the seed's forecast stream for member *k*
//! ([`crate::foundation::rng::stream_for`]`(seed, Forecast, k)`), uniform, in this order:
//! displacement `d = (U(−6, 6), U(−6, 6))` km east and north; attenuation `a = U(0.6, 1.0)`;
//! turn `θ = U(−20, 20)`°; then three noise waves, each with direction `U(0, 360)`°,
//! wavelength `U(20, 60)` km, phase `U(0, 360)`° and velocity direction `U(0, 360)`°.
//! At lead time `L = t − t_k` the error grows as
//! `g(L) = 0.5 + 0.5·clamp(L / 48 h, 0, 1)` (half the error at and before the issue time,
//! the whole of it two days on), and the forecast at position `p`, depth `z`, time `t` is
//!
//! `F_k = (1 − e·g·(1 − a)) · R(e·g·θ) · U(p − e·g·d, z, t − e·g·6 h) + e·g·Σⱼ 0.02 m/s · ĉⱼ · cos(2π x·n̂ⱼ / λⱼ + φⱼ)`
//!
//! with `U` the truth, `R` a rotation, the attenuation clamped at zero, the time lag (the
//! forecast persists an earlier state of the ocean) clamped at the mission epoch, and `x`
//! the node's east/north position from the grid's south-west corner. `e` is the error
//! level: 0 is a perfect forecast, 1 the default, 2 twice the displacement, turn, lag,
//! attenuation and noise. A displaced point outside a gridded truth's support takes the
//! undisplaced value.
//!
//! Forecasts are gridded: on the truth's own horizontal grid and depths when it is
//! gridded, on a 0.05° grid of the window with [`ANALYTIC_DEPTHS_M`] when it is analytic,
//! always hourly from the epoch to a day past the horizon. A forecast of still water is still water.

use rand_chacha::rand_core::RngCore;
use serde::{Deserialize, Serialize};

use crate::foundation::geo::{GeoPoint, LocalFrame, rad_from_deg};
use crate::foundation::grid::{Axes4, Field4, GridError, GridGeometry, PointsAxis, Support, SupportPolicy};
use crate::foundation::provenance::Provenance;
use crate::foundation::rng::{self, Purpose};
use crate::world::currents::{CurrentError, CurrentField, CurrentModel, CurrentSpec, GriddedCurrent};

/// Depths (m) of the forecast grid of an analytic truth.
pub const ANALYTIC_DEPTHS_M: [f64; 8] = [0.0, 10.0, 25.0, 50.0, 100.0, 200.0, 500.0, 1000.0];

/// Largest accepted error level.
pub const MAX_FORECAST_ERROR: f64 = 5.0;

/// Shortest interval between issues (s): one an hour.
pub const MIN_ISSUE_INTERVAL_S: f64 = 3600.0;

const DISPLACEMENT_M: f64 = 6000.0;
const TURN_DEG: f64 = 20.0;
const LAG_S: f64 = 6.0 * 3600.0;
const GROWTH_S: f64 = 48.0 * 3600.0;
const NOISE_MPS: f64 = 0.02;
/// How far past the horizon a forecast reaches, for runs that fly longer than the episode.
const REACH_PAST_HORIZON_S: f64 = 86_400.0;

/// How planners' currents are made from the truth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ForecastSpec {
    /// Error level `e` (0: perfect; 1: the default; at most [`MAX_FORECAST_ERROR`]).
    pub error: f64,
    /// Seed of the forecast's errors.
    pub seed: u64,
    /// A fresh forecast every this many seconds; none: one forecast, at the start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub issue_interval_s: Option<f64>,
}

/// Why a forecast cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ForecastError {
    /// The error level is not in 0..=[`MAX_FORECAST_ERROR`].
    #[error("forecast error level {0} must be between 0 and {MAX_FORECAST_ERROR}")]
    Level(f64),
    /// The issue interval is too short or not finite.
    #[error("forecast issue interval {0} s must be at least {MIN_ISSUE_INTERVAL_S} s")]
    Interval(f64),
    /// The forecast grid is invalid.
    #[error("forecast grid: {0}")]
    Grid(#[from] GridError),
    /// The forecast is not a valid current.
    #[error("forecast currents: {0}")]
    Current(#[from] CurrentError),
}

/// One forecast: when it was issued and what it says.
#[derive(Debug, Clone, PartialEq)]
pub struct ForecastIssue {
    /// Issue time (s since the mission epoch).
    pub issued_s: f64,
    /// The forecast currents.
    pub currents: CurrentModel,
}

struct Draws {
    d_m: (f64, f64),
    a: f64,
    turn_rad: f64,
    waves: [(f64, f64, f64, f64); 3],
}

fn u(r: &mut impl RngCore, a: f64, b: f64) -> f64 {
    a + (b - a) * rng::uniform(r)
}

impl ForecastIssue {
    /// How well this forecast predicts `truth` from `from_s` to `to_s`: 1 − the RMS of the
    /// vector error over the RMS speed of the truth, over the forecast grid's nodes in that
    /// time (1: perfect; 0: no better than still water; negative: worse). `None` for still
    /// water or an empty time.
    pub fn skill_against(&self, truth: &CurrentModel, from_s: f64, to_s: f64) -> Option<f64> {
        let CurrentSpec::Gridded { field } = self.currents.spec() else {
            return None;
        };
        let a = &field.axes;
        let (mut err, mut speed, mut n) = (0.0, 0.0, 0);
        a.for_each_node(|p, z, t| {
            let k = n;
            n += 1;
            if !(from_s..=to_s).contains(&t) {
                return;
            }
            let Ok([tu, tv]) = truth.velocity(p, z, t) else {
                return;
            };
            let (du, dv) = (f64::from(field.u_mps[k]) - tu, f64::from(field.v_mps[k]) - tv);
            if du.is_finite() && dv.is_finite() {
                err += du * du + dv * dv;
                speed += tu * tu + tv * tv;
            }
        })
        .ok()?;
        (speed > 0.0).then(|| 1.0 - (err / speed).sqrt())
    }
}

impl ForecastSpec {
    /// Checks the level and interval.
    pub fn validate(&self) -> Result<(), ForecastError> {
        if !(self.error.is_finite() && (0.0..=MAX_FORECAST_ERROR).contains(&self.error)) {
            return Err(ForecastError::Level(self.error));
        }
        match self.issue_interval_s {
            Some(s) if !(s.is_finite() && s >= MIN_ISSUE_INTERVAL_S) => Err(ForecastError::Interval(s)),
            _ => Ok(()),
        }
    }

    /// Issue times over a mission of `horizon_s`.
    ///
    /// ```
    /// use glider_core::world::currents::ForecastSpec;
    /// let daily = ForecastSpec { error: 1.0, seed: 1, issue_interval_s: Some(86_400.0) };
    /// assert_eq!(daily.issue_times_s(216_000.0), vec![0.0, 86_400.0, 172_800.0]);
    /// assert_eq!(ForecastSpec { issue_interval_s: None, ..daily }.issue_times_s(216_000.0), vec![0.0]);
    /// ```
    pub fn issue_times_s(&self, horizon_s: f64) -> Vec<f64> {
        match self.issue_interval_s {
            Some(dt) if dt > 0.0 => (0..)
                .map(|k| f64::from(k) * dt)
                .take_while(|&t| t < horizon_s)
                .collect(),
            _ => vec![0.0],
        }
    }

    /// Every issue over a mission of `horizon_s` in `window` (the grid of an analytic
    /// truth), in time order.
    pub fn issues(
        &self,
        truth: &CurrentModel,
        window: &GridGeometry,
        horizon_s: f64,
    ) -> Result<Vec<ForecastIssue>, ForecastError> {
        self.validate()?;
        self.issue_times_s(horizon_s)
            .into_iter()
            .enumerate()
            .map(|(k, t)| {
                Ok(ForecastIssue {
                    issued_s: t,
                    currents: CurrentModel::new(self.issue(truth, window, horizon_s, k, t)?)?,
                })
            })
            .collect()
    }

    fn draws(&self, k: usize) -> Draws {
        let mut r = rng::stream_for(self.seed, Purpose::Forecast, k);
        let d_m = (
            u(&mut r, -DISPLACEMENT_M, DISPLACEMENT_M),
            u(&mut r, -DISPLACEMENT_M, DISPLACEMENT_M),
        );
        let a = u(&mut r, 0.6, 1.0);
        let turn_rad = rad_from_deg(u(&mut r, -TURN_DEG, TURN_DEG));
        let mut waves = [(0.0, 0.0, 0.0, 0.0); 3];
        for w in &mut waves {
            *w = (
                rad_from_deg(u(&mut r, 0.0, 360.0)),
                u(&mut r, 20_000.0, 60_000.0),
                rad_from_deg(u(&mut r, 0.0, 360.0)),
                rad_from_deg(u(&mut r, 0.0, 360.0)),
            );
        }
        Draws {
            d_m,
            a,
            turn_rad,
            waves,
        }
    }

    /// Issue `k`, made at `issued_s`.
    fn issue(
        &self,
        truth: &CurrentModel,
        window: &GridGeometry,
        horizon_s: f64,
        k: usize,
        issued_s: f64,
    ) -> Result<CurrentSpec, ForecastError> {
        let (geometry, depths, policy) = match truth.spec() {
            CurrentSpec::Off {} => return Ok(CurrentSpec::Off {}),
            // Planners may ask past the truth's last time: a forecast holds its last hour.
            CurrentSpec::Gridded { field } => (
                field.axes.geometry,
                field.axes.depth_m.clone(),
                SupportPolicy {
                    time: Support::Clamp,
                    ..field.policy
                },
            ),
            CurrentSpec::Analytic { .. } => (
                *window,
                PointsAxis::new("depth", ANALYTIC_DEPTHS_M.to_vec())?,
                SupportPolicy {
                    time: Support::Clamp,
                    depth: Support::Clamp,
                    horizontal: Support::Clamp,
                },
            ),
        };
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let hours = ((horizon_s + REACH_PAST_HORIZON_S) / 3600.0).ceil() as usize;
        let times: Vec<f64> = (0..=hours).map(|h| 3600.0 * h as f64).collect();
        let axes = Axes4 {
            time_s: PointsAxis::new("time", times)?,
            depth_m: depths,
            geometry,
        };
        let corner = GeoPoint::new(axes.geometry.lon.start, axes.geometry.lat.start)
            .to_lonlat("forecast grid corner")
            .map_err(|e| GridError::BadAxis {
                axis: "lat",
                reason: e.to_string(),
            })?;
        let corner = LocalFrame::new(corner);
        let dr = self.draws(k);
        let e = self.error;
        let at = |p, z: f64, t: f64| -> [f64; 2] {
            let g = 0.5 + 0.5 * ((t - issued_s) / GROWTH_S).clamp(0.0, 1.0);
            let s = e * g;
            let moved = LocalFrame::new(p).from_local(-s * dr.d_m.0, -s * dr.d_m.1);
            let t_seen = (t - s * LAG_S).max(0.0);
            let [uu, vv] = truth
                .velocity(moved, z, t_seen)
                .or_else(|_| truth.velocity(p, z, t_seen))
                .unwrap_or([f64::NAN, f64::NAN]);
            let gain = (1.0 - s * (1.0 - dr.a)).max(0.0);
            let (sin, cos) = (libm::sin(s * dr.turn_rad), libm::cos(s * dr.turn_rad));
            let (x, y) = corner.to_local(p);
            let (mut nu, mut nv) = (0.0, 0.0);
            for &(dir, wavelength, phase, vel_dir) in &dr.waves {
                let along = x * libm::sin(dir) + y * libm::cos(dir);
                let c = NOISE_MPS * libm::cos(core::f64::consts::TAU * along / wavelength + phase);
                nu += c * libm::sin(vel_dir);
                nv += c * libm::cos(vel_dir);
            }
            [
                gain * (cos * uu - sin * vv) + s * nu,
                gain * (sin * uu + cos * vv) + s * nv,
            ]
        };
        let uf = Field4::from_fn("forecast u", axes.clone(), |p, z, t| at(p, z, t)[0])?;
        let vf = Field4::from_fn("forecast v", axes.clone(), |p, z, t| at(p, z, t)[1])?;
        let provenance = Provenance::derived(
            "forecast of the truth currents (world::currents::forecast error model)",
            vec![
                truth.provenance(),
                Provenance::generator(
                    "current_forecast",
                    &serde_json::json!({ "spec": self, "issue": k, "issued_s": issued_s }),
                ),
            ],
        );
        Ok(CurrentSpec::Gridded {
            field: Box::new(GriddedCurrent::new(axes, uf.values, vf.values, policy, provenance)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::episode::Episode;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn csf() -> Episode {
        Episode::from_json(include_str!("../../../../../episodes/csf/episode.json")).unwrap()
    }

    fn skills(error: f64, every: Option<f64>) -> Vec<f64> {
        let e = csf();
        let spec = ForecastSpec {
            error,
            seed: 3,
            issue_interval_s: every,
        };
        let window = *e.bathymetry().geometry();
        spec.issues(e.currents(), &window, e.mission().clock.horizon_s)
            .unwrap()
            .iter()
            .map(|f| f.skill_against(e.currents(), 0.0, f64::INFINITY).unwrap())
            .collect()
    }

    #[test]
    fn a_perfect_forecast_is_the_truth_and_errors_grow_with_the_level() {
        // Level 0 samples the truth onto its own grid hourly: exact but for f32 rounding.
        assert!(skills(0.0, None)[0] > 1.0 - 1e-6);
        let (one, two) = (skills(1.0, None)[0], skills(2.0, None)[0]);
        assert!(one < 0.97 && two < one, "skills {one} {two}");
    }

    #[test]
    fn issues_are_daily_seeded_and_repeatable() {
        let daily = skills(1.0, Some(86_400.0));
        assert_eq!(daily.len(), 3, "60 h at 24 h: issues at 0, 24 and 48 h");
        assert_eq!(daily, skills(1.0, Some(86_400.0)));
        // Each issue draws its own errors from the seed's forecast stream, member by member.
        assert_eq!(daily[0], skills(1.0, None)[0]);
        assert_ne!(daily[1], daily[0]);
    }

    #[test]
    fn bad_levels_and_intervals_are_refused() {
        let e = csf();
        let w = *e.bathymetry().geometry();
        for (error, every) in [
            (f64::NAN, None),
            (-0.5, None),
            (6.0, None),
            (1.0, Some(60.0)),
            (1.0, Some(f64::INFINITY)),
        ] {
            let spec = ForecastSpec {
                error,
                seed: 1,
                issue_interval_s: every,
            };
            assert!(spec.issues(e.currents(), &w, 3600.0).is_err(), "{error} {every:?}");
        }
    }

    #[test]
    fn still_water_forecasts_still_water() {
        let spec = ForecastSpec {
            error: 2.0,
            seed: 1,
            issue_interval_s: None,
        };
        let w = *csf().bathymetry().geometry();
        let f = spec.issues(&CurrentModel::off(), &w, 3600.0).unwrap();
        assert_eq!(f[0].currents.spec(), &CurrentSpec::Off {});
    }
}
