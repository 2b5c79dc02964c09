//! The steady-state flight model: at each sample the glider is in equilibrium, the angle
//! of attack α solves the implicit lift/drag balance
//! `(Cd0 + Cd1 α²) / ((ah + aw) tan(α + θ)) = α` for the measured pitch θ, and the
//! incident speed follows from the buoyancy along the glide path:
//! `U² = 2 (FB − Fg) sin(θ + α) / ((Cd0 + Cd1 α²) ρ S)` (0 where negative).
//!
//! As in gliderflight 1.2.1, α comes from a 100-node table over |θ| in [0.05°, 60°]
//! (numpy `linspace`) interpolated linearly, and is 0 outside it. gliderflight fills the
//! table with `scipy.optimize.fsolve` started at θ/50 and keeps fsolve's last iterate
//! where it fails to converge (low pitch); this module fills it with the true root,
//! bracketed on (−θ, π/2 − θ) where the balance changes sign once, and solved to the
//! last bits, so on converged nodes both agree to round-off and on the others this one is
//! right. The safeguarded Newton is written here rather than taken from a crate because it
//! is twenty lines and its bracket is the model's own (−θ, π/2 − θ).

use super::{Coefficients, FlightError, FlightRecord, FlightResult, interp, record_net_buoyancy_n};

/// Number of table nodes.
pub const TABLE_NODES: usize = 100;
/// Smallest |pitch| in the table (rad): 0.05°.
pub const TABLE_MIN_RAD: f64 = 0.05 * core::f64::consts::PI / 180.;
/// Largest |pitch| in the table (rad): 60°.
pub const TABLE_MAX_RAD: f64 = 60. * core::f64::consts::PI / 180.;

/// The angle-of-attack table: α at each |pitch| node.
#[derive(Debug, Clone, PartialEq)]
pub struct AoaTable {
    /// |pitch| nodes (rad), as `numpy.linspace(0.05°, 60°, 100)`.
    pub pitch_rad: Vec<f64>,
    /// The root α (rad) at each node.
    pub alpha_rad: Vec<f64>,
}

impl AoaTable {
    /// Solves every node for the coefficients' drag and lift.
    pub fn new(c: &Coefficients) -> Self {
        let pitch_rad = linspace(TABLE_MIN_RAD, TABLE_MAX_RAD, TABLE_NODES);
        let alpha_rad = pitch_rad.iter().map(|&p| angle_of_attack_root(c, p)).collect();
        Self { pitch_rad, alpha_rad }
    }

    /// α for a measured pitch: interpolated in |pitch| with pitch's sign; 0 off the table.
    pub fn alpha(&self, pitch_rad: f64) -> f64 {
        let a = pitch_rad.abs();
        if !(TABLE_MIN_RAD..=TABLE_MAX_RAD).contains(&a) {
            return 0.;
        }
        // The nodes are evenly spaced: start the search at the right node, not by bisection.
        let step = (TABLE_MAX_RAD - TABLE_MIN_RAD) / (TABLE_NODES - 1) as f64;
        let guess = (((a - TABLE_MIN_RAD) / step) as usize).min(TABLE_NODES - 1);
        interp::np_interp_from(a, &self.pitch_rad, &self.alpha_rad, guess) * sign(pitch_rad)
    }
}

/// The implicit balance whose zero is the angle of attack (gliderflight's `model_fun`).
pub fn balance(c: &Coefficients, alpha_rad: f64, pitch_rad: f64) -> f64 {
    (c.cd0 + c.cd1_per_rad2 * alpha_rad * alpha_rad)
        / ((c.ah_per_rad + c.aw_per_rad) * libm::tan(alpha_rad + pitch_rad))
        - alpha_rad
}

/// The root of [`balance`] on (−θ, π/2 − θ) for a pitch θ in (0, π/2): safeguarded
/// Newton inside a shrinking bracket (a bisection step whenever Newton would leave it),
/// stopped when the bracket is a few ulps wide or the step is below round-off.
///
/// ```
/// use glider_core::vehicle::flight::{FlightParams, steady};
/// let p = FlightParams::from_json(include_str!("../../../../../tests/data/flight/slocum_params.json")).unwrap();
/// let c = p.coefficients().unwrap();
/// let alpha = steady::angle_of_attack_root(&c, 0.4);
/// assert!(steady::balance(&c, alpha, 0.4).abs() < 1e-12);
/// ```
pub fn angle_of_attack_root(c: &Coefficients, pitch_rad: f64) -> f64 {
    let k = c.ah_per_rad + c.aw_per_rad;
    // balance > 0 just above −θ (tan → 0⁺) and < 0 just below π/2 − θ (tan → ∞).
    let (mut lo, mut hi) = (-pitch_rad, core::f64::consts::FRAC_PI_2 - pitch_rad);
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let (sin, cos) = libm::sincos(x + pitch_rad);
        let drag = c.cd0 + c.cd1_per_rad2 * x * x;
        let f = drag * cos / (k * sin) - x;
        if f == 0. {
            return x;
        }
        if f > 0. {
            lo = x;
        } else {
            hi = x;
        }
        let df = 2. * c.cd1_per_rad2 * x * cos / (k * sin) - drag / (k * sin * sin) - 1.;
        let newton = x - f / df;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 4. * f64::EPSILON * x.abs().max(1e-300) || hi - lo <= 4. * f64::EPSILON * hi.abs() {
            return next;
        }
        x = next;
    }
    x
}

/// Runs the steady model on a record.
///
/// ```
/// use glider_core::vehicle::flight::{FlightParams, FlightRecord, steady};
/// let p = FlightParams::from_json(include_str!("../../../../../tests/data/flight/slocum_params.json")).unwrap();
/// let rec = FlightRecord {
///     time_s: vec![0., 4., 8.],
///     pressure_bar: vec![1.0, 1.06, 1.12],
///     pitch_rad: vec![-0.4; 3],
///     buoyancy_change_cc: vec![-200.; 3],
///     density_kgm3: vec![1025.9; 3],
/// };
/// let out = steady::solve(&rec, &p.coefficients().unwrap(), 1025.).unwrap();
/// assert!(out.w_up_mps.iter().all(|&w| w < 0.)); // diving
/// ```
pub fn solve(record: &FlightRecord, c: &Coefficients, rho0_kgm3: f64) -> Result<FlightResult, FlightError> {
    record.validate()?;
    c.validate()?;
    Ok(solve_with_table(record, c, rho0_kgm3, &AoaTable::new(c)))
}

/// The equilibrium glide at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Glide {
    /// Horizontal speed through water (m/s).
    pub u_mps: f64,
    /// Vertical speed through water (m/s, positive up).
    pub w_up_mps: f64,
    /// Incident speed (m/s).
    pub speed_mps: f64,
    /// Angle of attack (rad).
    pub alpha_rad: f64,
}

/// The steady glide for a pitch, a net buoyancy `FB − Fg` (N) and a density.
pub fn glide(c: &Coefficients, table: &AoaTable, pitch_rad: f64, net_buoyancy_n: f64, rho_kgm3: f64) -> Glide {
    let alpha = table.alpha(pitch_rad);
    let (sin, cos) = libm::sincos(pitch_rad + alpha);
    let q = net_buoyancy_n * sin / (c.cd0 + c.cd1_per_rad2 * alpha * alpha);
    let u2 = 2. * q / rho_kgm3 / c.s_m2;
    let speed = if u2 < 0. { 0. } else { u2.sqrt() };
    Glide {
        u_mps: cos * speed,
        w_up_mps: sin * speed,
        speed_mps: speed,
        alpha_rad: alpha,
    }
}

/// Runs the steady model with a table already built for `c`.
pub fn solve_with_table(record: &FlightRecord, c: &Coefficients, rho0_kgm3: f64, table: &AoaTable) -> FlightResult {
    let dhdt = record.depth_rate_up_mps(rho0_kgm3);
    let fbg = record_net_buoyancy_n(record, c);
    let mut out = FlightResult {
        t_s: record.time_s.clone(),
        pitch_rad: record.pitch_rad.clone(),
        ..FlightResult::default()
    };
    for i in 0..record.len() {
        let g = glide(c, table, record.pitch_rad[i], fbg[i], record.density_kgm3[i]);
        let ww = dhdt[i] - g.w_up_mps;
        out.u_mps.push(g.u_mps);
        out.w_up_mps.push(g.w_up_mps);
        out.speed_mps.push(g.speed_mps);
        out.alpha_rad.push(g.alpha_rad);
        out.water_w_up_mps.push(ww);
        // gliderflight reports `ww * 0`, keeping the sign of zero.
        out.height_m.push(ww * 0.);
    }
    out
}

/// `numpy.linspace(start, stop, num)`: `start + k·step`, the last node exactly `stop`.
fn linspace(start: f64, stop: f64, num: usize) -> Vec<f64> {
    let step = (stop - start) / (num - 1) as f64;
    let mut v: Vec<f64> = (0..num).map(|k| k as f64 * step + start).collect();
    v[num - 1] = stop;
    v
}

fn sign(x: f64) -> f64 {
    if x > 0. {
        1.
    } else if x < 0. {
        -1.
    } else {
        0.
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::flight::FlightParams;

    fn coefficients() -> Coefficients {
        FlightParams::from_json(include_str!("../../../../../tests/data/flight/slocum_params.json"))
            .unwrap()
            .coefficients()
            .unwrap()
    }

    #[test]
    fn every_table_node_is_a_root_of_the_balance() {
        let c = coefficients();
        let t = AoaTable::new(&c);
        for (&p, &a) in t.pitch_rad.iter().zip(&t.alpha_rad) {
            assert!(a > -p && a < core::f64::consts::FRAC_PI_2 - p);
            assert!(
                balance(&c, a, p).abs() < 1e-9,
                "pitch {p}: residual {}",
                balance(&c, a, p)
            );
        }
    }

    #[test]
    fn pitch_off_the_table_has_zero_angle_of_attack() {
        let t = AoaTable::new(&coefficients());
        assert_eq!(t.alpha(0.0), 0.);
        assert_eq!(t.alpha(1.2), 0.);
        assert!(t.alpha(-0.4) < 0. && t.alpha(0.4) > 0.);
        assert_eq!(t.alpha(-0.4), -t.alpha(0.4));
    }

    #[test]
    fn positive_net_buoyancy_with_nose_down_gives_no_speed() {
        let c = coefficients();
        let rec = FlightRecord {
            time_s: vec![0., 1.],
            pressure_bar: vec![1., 1.],
            pitch_rad: vec![-0.4, -0.4],
            buoyancy_change_cc: vec![300., 300.],
            density_kgm3: vec![1025., 1025.],
        };
        let out = solve(&rec, &c, 1025.).unwrap();
        assert_eq!(out.speed_mps, vec![0., 0.]);
    }

    #[test]
    fn bad_record_is_refused_by_name() {
        let c = coefficients();
        let mut rec = FlightRecord {
            time_s: vec![0., 1.],
            pressure_bar: vec![1., f64::NAN],
            pitch_rad: vec![0.4; 2],
            buoyancy_change_cc: vec![1.; 2],
            density_kgm3: vec![1025.; 2],
        };
        let e = solve(&rec, &c, 1025.).unwrap_err();
        assert!(e.to_string().contains("pressure_bar"), "{e}");
        rec.pressure_bar[1] = 1.;
        rec.time_s[1] = 0.;
        assert!(matches!(
            solve(&rec, &c, 1025.),
            Err(FlightError::TimeNotIncreasing { row: 1, .. })
        ));
    }
}
