//! Calibration of the flight coefficients `Cd0`, `Vg` and `mg` against the measured
//! depth rate, as gliderflight 1.2.1's `SteadyStateCalibrate` and `DynamicCalibrate` do:
//! the parameters are scaled by gliderflight's reference values (Cd0 0.15, Vg 62, mg 65),
//! the cost is the mean of `(U sin(θ + α) − dhdt)²` over the samples the mask keeps, and
//! it is minimised with Nelder–Mead as `scipy.optimize.fmin` runs it (initial simplex
//! +5 % per parameter, reflection 1, expansion 2, contraction and shrink 0.5, stopping
//! when the simplex spans at most `xtol` and its costs at most `ftol = 1e-4`, or after
//! 200 evaluations per parameter). gliderflight uses `xtol` 1e-4 for the steady model and
//! 1e-2 for the dynamic one.

use serde::{Deserialize, Serialize};

use super::steady::AoaTable;
use super::{Coefficients, DynamicSettings, FlightError, FlightRecord, FlightResult, dynamic, steady};

/// A coefficient that can be calibrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Parameter {
    /// Parasite drag coefficient.
    #[serde(rename = "Cd0")]
    Cd0,
    /// Glider volume (m³).
    #[serde(rename = "Vg")]
    Vg,
    /// Glider mass (kg).
    #[serde(rename = "mg")]
    Mg,
}

impl Parameter {
    /// gliderflight's `REFERENCE_VALUES` scale for this parameter.
    pub fn reference(self) -> f64 {
        match self {
            Self::Cd0 => 0.15,
            Self::Vg => 62.,
            Self::Mg => 65.,
        }
    }

    /// The name as in `params.json`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cd0 => "Cd0",
            Self::Vg => "Vg",
            Self::Mg => "mg",
        }
    }

    /// Parses a name as in `params.json`.
    pub fn parse(name: &str) -> Result<Self, FlightError> {
        match name {
            "Cd0" => Ok(Self::Cd0),
            "Vg" => Ok(Self::Vg),
            "mg" => Ok(Self::Mg),
            other => Err(FlightError::Calibration(format!(
                "unknown parameter `{other}`: choose Cd0, Vg or mg"
            ))),
        }
    }

    fn get(self, c: &Coefficients) -> f64 {
        match self {
            Self::Cd0 => c.cd0,
            Self::Vg => c.vg_m3,
            Self::Mg => c.mg_kg,
        }
    }

    fn set(self, c: &mut Coefficients, v: f64) {
        match self {
            Self::Cd0 => c.cd0 = v,
            Self::Vg => c.vg_m3 = v,
            Self::Mg => c.mg_kg = v,
        }
    }
}

/// Which model is calibrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Model {
    /// The steady model with this `rho0` (kg m⁻³).
    Steady {
        /// Density for the depth rate.
        rho0_kgm3: f64,
    },
    /// The dynamic model with these settings.
    Dynamic(DynamicSettings),
}

/// The fitted coefficients and how well they fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// Fitted values, in the order asked.
    pub fitted: Vec<(Parameter, f64)>,
    /// RMS of `w − dhdt` (m/s) over the kept samples with the starting coefficients.
    pub rms_before_mps: f64,
    /// The same with the fitted coefficients.
    pub rms_after_mps: f64,
    /// Kept samples.
    pub samples_used: usize,
    /// Cost evaluations (model runs).
    pub evaluations: usize,
    /// Nelder–Mead iterations.
    pub iterations: usize,
    /// Whether it stopped on the tolerances rather than on the evaluation limit.
    pub converged: bool,
}

/// Runs a model with coefficients `c` (the steady table rebuilt only when Cd0 changed).
struct Runner<'a> {
    record: &'a FlightRecord,
    model: Model,
    table: Option<(f64, AoaTable)>,
}

impl Runner<'_> {
    fn run(&mut self, c: &Coefficients) -> Result<FlightResult, FlightError> {
        match self.model {
            Model::Steady { rho0_kgm3 } => {
                if self.table.as_ref().is_none_or(|(cd0, _)| *cd0 != c.cd0) {
                    self.table = Some((c.cd0, AoaTable::new(c)));
                }
                let table = &self.table.as_ref().expect("table set above").1;
                Ok(steady::solve_with_table(self.record, c, rho0_kgm3, table))
            }
            Model::Dynamic(s) => Ok(dynamic::solve(self.record, c, &s)?.0),
        }
    }
}

/// Mean squared misfit of `U sin(θ + α)` to `dhdt` over the kept samples (NaN skipped).
fn cost(out: &FlightResult, dhdt: &[f64], exclude: &[bool]) -> f64 {
    let (mut sum, mut n) = (0., 0usize);
    for i in 0..out.len() {
        if exclude[i] {
            continue;
        }
        let w = out.speed_mps[i] * libm::sin(out.pitch_rad[i] + out.alpha_rad[i]);
        let e = (w - dhdt[i]) * (w - dhdt[i]);
        if !e.is_nan() {
            sum += e;
            n += 1;
        }
    }
    if n == 0 { f64::NAN } else { sum / n as f64 }
}

/// Fits `parameters` of `start` to the record's depth rate. `exclude[i]` drops sample `i`
/// (gliderflight's mask: near the surface, dive apices, pycnoclines…).
///
/// ```
/// use glider_core::vehicle::flight::{FlightParams, FlightRecord, calibrate, steady};
/// let p = FlightParams::from_json(include_str!("../../../../../tests/data/flight/slocum_params.json")).unwrap();
/// let truth = p.coefficients().unwrap();
/// // A record whose depth rate is exactly the steady model's with mg = 60 kg.
/// let n = 120;
/// let pitch: Vec<f64> = (0..n).map(|i| if (i / 30) % 2 == 0 { -0.4 } else { 0.4 }).collect();
/// let cc: Vec<f64> = pitch.iter().map(|p| if *p < 0. { -200. } else { 200. }).collect();
/// let mut rec = FlightRecord { time_s: (0..n).map(|i| 4. * i as f64).collect(), pressure_bar: vec![1.; n],
///     pitch_rad: pitch, buoyancy_change_cc: cc, density_kgm3: vec![1025.9; n] };
/// let w = steady::solve(&rec, &truth, 1025.).unwrap().w_up_mps;
/// let mut bar = 1.0;
/// for i in 0..n { rec.pressure_bar[i] = bar; bar -= w[i] * 4. * 1025. * 9.81 / 1e5; }
/// let start = truth.with(63., truth.vg_m3, truth.cd0);
/// let fit = calibrate::calibrate(&rec, &start, &[calibrate::Parameter::Mg],
///     calibrate::Model::Steady { rho0_kgm3: 1025. }, &vec![false; n], 1e-6).unwrap();
/// assert!((fit.fitted[0].1 - 60.).abs() < 0.05, "{:?}", fit.fitted);
/// ```
pub fn calibrate(
    record: &FlightRecord,
    start: &Coefficients,
    parameters: &[Parameter],
    model: Model,
    exclude: &[bool],
    xtol: f64,
) -> Result<Calibration, FlightError> {
    record.validate()?;
    start.validate()?;
    if parameters.is_empty() {
        return Err(FlightError::Calibration(
            "no parameter to fit: name one or more of Cd0, Vg, mg".into(),
        ));
    }
    if exclude.len() != record.len() {
        return Err(FlightError::Calibration(format!(
            "the mask has {} entries for {} samples",
            exclude.len(),
            record.len()
        )));
    }
    let samples_used = exclude.iter().filter(|e| !**e).count();
    if samples_used == 0 {
        return Err(FlightError::Calibration("every sample is masked".into()));
    }
    let rho0 = match model {
        Model::Steady { rho0_kgm3 } => rho0_kgm3,
        Model::Dynamic(s) => s.rho0_kgm3,
    };
    let dhdt = record.depth_rate_up_mps(rho0);
    let mut runner = Runner {
        record,
        model,
        table: None,
    };
    let coefficients_at = |x: &[f64]| {
        let mut c = *start;
        for (p, xi) in parameters.iter().zip(x) {
            p.set(&mut c, xi * p.reference());
        }
        c
    };
    let mut first_error = None;
    let mut objective = |x: &[f64]| -> f64 {
        let c = coefficients_at(x);
        // A trial outside the physical range costs infinity rather than stopping the search.
        if c.validate().is_err() {
            return f64::INFINITY;
        }
        match runner.run(&c) {
            Ok(out) => cost(&out, &dhdt, exclude),
            Err(e) => {
                first_error.get_or_insert(e);
                f64::INFINITY
            }
        }
    };
    let x0: Vec<f64> = parameters.iter().map(|p| p.get(start) / p.reference()).collect();
    let before = objective(&x0);
    let nm = nelder_mead(&mut objective, &x0, xtol, 1e-4, 200 * parameters.len());
    if let Some(e) = first_error.filter(|_| !nm.fx.is_finite()) {
        return Err(e);
    }
    Ok(Calibration {
        fitted: parameters
            .iter()
            .zip(&nm.x)
            .map(|(p, x)| (*p, x * p.reference()))
            .collect(),
        rms_before_mps: before.sqrt(),
        rms_after_mps: nm.fx.sqrt(),
        samples_used,
        evaluations: nm.evaluations + 1,
        iterations: nm.iterations,
        converged: nm.converged,
    })
}

struct Minimum {
    x: Vec<f64>,
    fx: f64,
    evaluations: usize,
    iterations: usize,
    converged: bool,
}

/// `scipy.optimize.fmin` (non-adaptive Nelder–Mead, no bounds).
fn nelder_mead(f: &mut impl FnMut(&[f64]) -> f64, x0: &[f64], xatol: f64, fatol: f64, maxfun: usize) -> Minimum {
    let n = x0.len();
    let (rho, chi, psi, sigma) = (1., 2., 0.5, 0.5);
    let mut sim: Vec<Vec<f64>> = vec![x0.to_vec()];
    for k in 0..n {
        let mut y = x0.to_vec();
        y[k] = if y[k] != 0. { (1. + 0.05) * y[k] } else { 0.00025 };
        sim.push(y);
    }
    let mut calls = 0;
    let mut eval = |x: &[f64], calls: &mut usize| -> Option<f64> {
        if *calls >= maxfun {
            return None;
        }
        *calls += 1;
        Some(f(x))
    };
    let mut fsim = vec![f64::INFINITY; n + 1];
    for k in 0..=n {
        match eval(&sim[k], &mut calls) {
            Some(v) => fsim[k] = v,
            None => break,
        }
    }
    sort_simplex(&mut sim, &mut fsim);
    let mut iterations = 1;
    let mut converged = false;
    while calls < maxfun && iterations < maxfun {
        let xspread = sim[1..]
            .iter()
            .flat_map(|s| s.iter().zip(&sim[0]).map(|(a, b)| (a - b).abs()))
            .fold(0., f64::max);
        let fspread = fsim[1..].iter().map(|v| (fsim[0] - v).abs()).fold(0., f64::max);
        if xspread <= xatol && fspread <= fatol {
            converged = true;
            break;
        }
        let xbar: Vec<f64> = (0..n)
            .map(|j| sim[..n].iter().map(|s| s[j]).sum::<f64>() / n as f64)
            .collect();
        let worst = sim[n].clone();
        let along = |a: f64, b: f64| -> Vec<f64> { xbar.iter().zip(&worst).map(|(xb, w)| a * xb - b * w).collect() };
        let xr = along(1. + rho, rho);
        let Some(fxr) = eval(&xr, &mut calls) else { break };
        let mut shrink = false;
        if fxr < fsim[0] {
            let xe = along(1. + rho * chi, rho * chi);
            let Some(fxe) = eval(&xe, &mut calls) else { break };
            (sim[n], fsim[n]) = if fxe < fxr { (xe, fxe) } else { (xr, fxr) };
        } else if fxr < fsim[n - 1] {
            (sim[n], fsim[n]) = (xr, fxr);
        } else if fxr < fsim[n] {
            let xc = along(1. + psi * rho, psi * rho);
            let Some(fxc) = eval(&xc, &mut calls) else { break };
            if fxc <= fxr {
                (sim[n], fsim[n]) = (xc, fxc);
            } else {
                shrink = true;
            }
        } else {
            let xcc: Vec<f64> = xbar
                .iter()
                .zip(&worst)
                .map(|(xb, w)| (1. - psi) * xb + psi * w)
                .collect();
            let Some(fxcc) = eval(&xcc, &mut calls) else { break };
            if fxcc < fsim[n] {
                (sim[n], fsim[n]) = (xcc, fxcc);
            } else {
                shrink = true;
            }
        }
        if shrink {
            for j in 1..=n {
                sim[j] = sim[0].iter().zip(&sim[j]).map(|(b, s)| b + sigma * (s - b)).collect();
                let Some(v) = eval(&sim[j].clone(), &mut calls) else {
                    break;
                };
                fsim[j] = v;
            }
        }
        iterations += 1;
        sort_simplex(&mut sim, &mut fsim);
    }
    sort_simplex(&mut sim, &mut fsim);
    Minimum {
        x: sim[0].clone(),
        fx: fsim[0],
        evaluations: calls,
        iterations,
        converged,
    }
}

fn sort_simplex(sim: &mut Vec<Vec<f64>>, fsim: &mut Vec<f64>) {
    let mut order: Vec<usize> = (0..fsim.len()).collect();
    order.sort_by(|&a, &b| fsim[a].total_cmp(&fsim[b]));
    *sim = order.iter().map(|&i| sim[i].clone()).collect();
    *fsim = order.iter().map(|&i| fsim[i]).collect();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nelder_mead_finds_the_rosenbrock_minimum() {
        let mut f = |x: &[f64]| {
            let (a, b) = (1. - x[0], x[1] - x[0] * x[0]);
            a * a + 100. * b * b
        };
        let m = nelder_mead(&mut f, &[-1.2, 1.], 1e-8, 1e-12, 2000);
        assert!(m.converged);
        assert!((m.x[0] - 1.).abs() < 1e-6 && (m.x[1] - 1.).abs() < 1e-6, "{:?}", m.x);
    }

    #[test]
    fn unknown_parameter_is_named() {
        let e = Parameter::parse("Cd1").unwrap_err();
        assert!(e.to_string().contains("Cd1"));
    }
}
