//! The dynamic flight model: Newton's second law for the glider's horizontal and vertical
//! speed through water (u, w, positive up), with added mass along (k1) and across (k2)
//! the hull through the inverted mass matrix, lift and drag from the angle of attack
//! `α = atan2(w, u) − θ`, and the net buoyancy; the height is the integral of w.
//!
//! As in gliderflight 1.2.1 (`DynamicGliderModel`, one interval, `max_CPUs = 1`): the
//! forcing is interpolated linearly between samples (`interp1d`, extrapolating), the
//! record is integrated from rest with [`rk45`] (scipy's RK45) and read at
//! the sample times, and while the interpolated surface flag is non-zero (pressure below
//! `max_depth_considered_surface × 10⁴` Pa at either bracketing sample) the state relaxes
//! to rest with a 5 s time scale, height included.

use super::interp::Interval;
use super::rk45::{self, Stats, Tolerances};
use super::{Coefficients, DynamicSettings, FlightError, FlightRecord, FlightResult, record_net_buoyancy_n};

/// Forcing columns sampled at the record's times.
struct Forcing<'a> {
    time_s: &'a [f64],
    fbg_n: Vec<f64>,
    pitch_rad: &'a [f64],
    rho_kgm3: &'a [f64],
    m: [Vec<f64>; 4],
    at_surface: Vec<f64>,
}

/// The inverted mass matrix (M11, M12, M21, M22) for a pitch.
pub fn inverted_mass_matrix(mg_kg: f64, k1: f64, k2: f64, pitch_rad: f64) -> [f64; 4] {
    let m11 = k1 * mg_kg;
    let m22 = k2 * mg_kg;
    let cos = libm::cos(pitch_rad);
    let c2 = cos * cos;
    let cs = cos * libm::sin(pitch_rad);
    let denom = mg_kg * mg_kg + (m22 + m11) * mg_kg + m11 * m22;
    let a11 = ((m22 - m11) * c2 + m11 + mg_kg) / denom;
    let a12 = ((m22 - m11) * cs) / denom;
    let a22 = (-(m22 - m11) * c2 + m22 + mg_kg) / denom;
    [a11, a12, a12, a22]
}

/// d(u, w)/dt of the dynamic model (gliderflight's right-hand side) at through-water
/// velocity `uw` (w positive up): lift and drag at `α = atan2(w, u) − θ`, the net buoyancy,
/// and the inverted mass matrix `m`; `stall(α)` scales the lift (1 with stall disabled).
pub fn acceleration(
    c: &Coefficients,
    pitch_rad: f64,
    net_buoyancy_n: f64,
    rho_kgm3: f64,
    m: [f64; 4],
    uw: [f64; 2],
    stall: impl Fn(f64) -> f64,
) -> [f64; 2] {
    let (u, w) = (uw[0], uw[1]);
    let speed = (u * u + w * w).sqrt();
    let alpha = libm::atan2(w, u) - pitch_rad;
    let q = 0.5 * rho_kgm3 * c.s_m2 * (speed * speed);
    let lift = q * (c.aw_per_rad + c.ah_per_rad) * alpha * stall(alpha);
    let drag = q * (c.cd0 + c.cd1_per_rad2 * (alpha * alpha));
    let (sin, cos) = (libm::sin(pitch_rad + alpha), libm::cos(pitch_rad + alpha));
    let fx = -cos * drag + sin * lift;
    let fy = -cos * lift - sin * drag + net_buoyancy_n;
    [m[0] * fx + m[1] * fy, m[2] * fx + m[3] * fy]
}

fn stall_factor(s: &DynamicSettings, alpha_rad: f64) -> f64 {
    let a = alpha_rad.abs();
    if a < s.alpha_linear_rad {
        return 1.;
    }
    let tau = s.alpha_stall_rad - s.alpha_linear_rad;
    if tau < 1e-9 {
        1.
    } else {
        libm::exp(-(a - s.alpha_linear_rad) / tau)
    }
}

/// Runs the dynamic model on a record; also returns the integrator's counters.
///
/// ```
/// use glider_core::vehicle::flight::{FlightParams, FlightRecord, dynamic};
/// let p = FlightParams::from_json(include_str!("../../../../../tests/data/flight/slocum_params.json")).unwrap();
/// let n = 200;
/// let rec = FlightRecord {
///     time_s: (0..n).map(|i| 4. * i as f64).collect(),
///     pressure_bar: (0..n).map(|i| 1.0 + 0.004 * i as f64).collect(),
///     pitch_rad: vec![-0.4; n],
///     buoyancy_change_cc: vec![-200.; n],
///     density_kgm3: vec![1025.9; n],
/// };
/// let (out, _) = dynamic::solve(&rec, &p.coefficients().unwrap(), &p.dynamic_settings().unwrap()).unwrap();
/// // From rest it accelerates to the steady glide.
/// assert_eq!(out.speed_mps[0], 0.);
/// assert!(out.speed_mps[n - 1] > 0.25 && out.w_up_mps[n - 1] < 0.);
/// ```
pub fn solve(
    record: &FlightRecord,
    c: &Coefficients,
    s: &DynamicSettings,
) -> Result<(FlightResult, Stats), FlightError> {
    record.validate()?;
    c.validate()?;
    let tolerances = Tolerances {
        rtol: s.rtol,
        atol: s.atol,
        first_step: s.first_step_s,
    };
    let threshold_pa = s.surface_depth_m * 1e4;
    let mut m: [Vec<f64>; 4] = Default::default();
    for &p in &record.pitch_rad {
        let mm = inverted_mass_matrix(c.mg_kg, s.k1, s.k2, p);
        for (col, v) in m.iter_mut().zip(mm) {
            col.push(v);
        }
    }
    let forcing = Forcing {
        time_s: &record.time_s,
        fbg_n: record_net_buoyancy_n(record, c),
        pitch_rad: &record.pitch_rad,
        rho_kgm3: &record.density_kgm3,
        m,
        at_surface: record
            .pressure_bar
            .iter()
            .map(|p| if p * 1e5 < threshold_pa { 1. } else { 0. })
            .collect(),
    };
    let rhs = |t: f64, y: &[f64; 3]| -> [f64; 3] {
        let f = &forcing;
        let at = Interval::locate(f.time_s, t);
        if at.eval(f.time_s, &f.at_surface) != 0. {
            return [-y[0] / 5., -y[1] / 5., -y[2] / 5.];
        }
        let a = acceleration(
            c,
            at.eval(f.time_s, f.pitch_rad),
            at.eval(f.time_s, &f.fbg_n),
            at.eval(f.time_s, f.rho_kgm3),
            [0, 1, 2, 3].map(|k| at.eval(f.time_s, &f.m[k])),
            [y[0], y[1]],
            |alpha| stall_factor(s, alpha),
        );
        [a[0], a[1], y[1]]
    };
    let (ys, stats) = rk45::integrate(rhs, [0.; 3], &record.time_s, tolerances)?;
    let dhdt = record.depth_rate_up_mps(s.rho0_kgm3);
    let mut out = FlightResult {
        t_s: record.time_s.clone(),
        pitch_rad: record.pitch_rad.clone(),
        ..FlightResult::default()
    };
    for (i, y) in ys.iter().enumerate() {
        let (u, w) = (y[0], y[1]);
        out.u_mps.push(u);
        out.w_up_mps.push(w);
        out.speed_mps.push((u * u + w * w).sqrt());
        out.alpha_rad.push(libm::atan2(w, u) - record.pitch_rad[i]);
        out.water_w_up_mps.push(dhdt[i] - w);
        out.height_m.push(y[2]);
    }
    Ok((out, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_matrix_inverts_the_added_mass_matrix() {
        let (mg, k1, k2, p) = (60., 0.2, 0.92, 0.3);
        let inv = inverted_mass_matrix(mg, k1, k2, p);
        // The mass matrix in the earth frame: mg·I + R diag(k1 mg, k2 mg) Rᵀ.
        let (c, s) = (libm::cos(p), libm::sin(p));
        let (a, b) = (k1 * mg, k2 * mg);
        let m = [
            mg + a * c * c + b * s * s,
            (a - b) * c * s,
            (a - b) * c * s,
            mg + a * s * s + b * c * c,
        ];
        let prod = [
            m[0] * inv[0] + m[1] * inv[2],
            m[0] * inv[1] + m[1] * inv[3],
            m[2] * inv[0] + m[3] * inv[2],
            m[2] * inv[1] + m[3] * inv[3],
        ];
        for (got, want) in prod.iter().zip([1., 0., 0., 1.]) {
            assert!((got - want).abs() < 1e-14, "{prod:?}");
        }
    }

    #[test]
    fn stall_factor_is_one_below_the_linear_limit() {
        let s = DynamicSettings {
            alpha_linear_rad: 0.2,
            alpha_stall_rad: 0.4,
            ..DynamicSettings::default()
        };
        assert_eq!(stall_factor(&s, 0.1), 1.);
        assert!((stall_factor(&s, 0.4) - libm::exp(-1.)).abs() < 1e-15);
    }
}
