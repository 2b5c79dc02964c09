//! The engine's forward flight tiers: with `steady-flight` or `dynamic-flight` the dive
//! controller commands pitch and buoyancy (± the vehicle's pitch angle and pump volume,
//! nose down and heavy while descending, nose up and light while climbing), and the
//! glider's horizontal and vertical speed through water come from the Slocum flight
//! model ([`crate::vehicle::flight`]) instead of fixed rates. The 4D current is added as before.
//!
//! * `steady-flight`: the equilibrium glide for the command at the current depth (the
//!   hull's compressibility makes it depth-dependent), so speeds jump at inflections.
//! * `dynamic-flight`: the glider's through-water velocity is integrated with inertia and
//!   added mass (adaptive RK45 within each engine step), from rest at deployment; at an
//!   inflection it decelerates and turns over. At the surface it relaxes to rest with a
//!   5 s time scale, as gliderflight does.
//!
//! The energy proxy is the hydraulic work of the buoyancy pump: at each bottom
//! inflection the pump moves twice the pump volume from the hull to the bladder against
//! the ambient pressure, `W = ρ g z · 2 V` (the return to heavy at the top is done by
//! the ambient pressure, for free). In-situ density is the vehicle's constant.

use crate::vehicle::flight::G_MPS2;
use crate::vehicle::flight::dynamic::{acceleration, inverted_mass_matrix};
use crate::vehicle::flight::rk45::{self, Tolerances};
use crate::vehicle::flight::steady::AoaTable;
use crate::vehicle::flight::vehicle::{FlightTier, FlightVehicle};

/// What the controller commands for a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Command {
    /// Nose down, heavy.
    Dive,
    /// Nose up, light.
    Climb,
    /// At the surface, at rest.
    Surface,
}

impl Command {
    /// −1 nose down and heavy, +1 nose up and light; none at the surface.
    fn sign(self) -> Option<f64> {
        match self {
            Self::Dive => Some(-1.),
            Self::Climb => Some(1.),
            Self::Surface => None,
        }
    }
}

/// Through-water speeds for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepSpeeds {
    /// Mean horizontal speed through water (m/s).
    pub horizontal_mps: f64,
    /// Mean vertical speed (m/s, positive down).
    pub down_mps: f64,
}

/// A glider's flight model through a run.
pub(crate) struct FlightModel {
    cfg: FlightVehicle,
    table: AoaTable,
    u_mps: f64,
    w_up_mps: f64,
    pump_work_j: f64,
}

impl FlightModel {
    /// The model for a vehicle's flight tier; `None` for the kinematic tier.
    pub(crate) fn new(cfg: &FlightVehicle) -> Option<Self> {
        (cfg.tier != FlightTier::Kinematic).then(|| Self {
            cfg: *cfg,
            table: AoaTable::new(&cfg.coefficients),
            u_mps: 0.,
            w_up_mps: 0.,
            pump_work_j: 0.,
        })
    }

    /// Pump work so far (J).
    pub(crate) fn pump_work_j(&self) -> f64 {
        self.pump_work_j
    }

    /// The steady climb rate near the surface (m/s): the controller's look-ahead uses it.
    pub(crate) fn climb_rate_mps(&self) -> f64 {
        self.steady(Command::Climb, 0.).1.max(1e-3)
    }

    /// The equilibrium (u, w up) for a command at a depth; rest at the surface.
    fn steady(&self, command: Command, depth_m: f64) -> (f64, f64) {
        let Some(sign) = command.sign() else { return (0., 0.) };
        let g = self.cfg.glide(&self.table, sign, depth_m);
        (g.u_mps, g.w_up_mps)
    }

    /// Speeds for a step of `dt_s` under `command`, starting at `depth_m`.
    pub(crate) fn advance(&mut self, command: Command, depth_m: f64, dt_s: f64) -> StepSpeeds {
        match self.cfg.tier {
            FlightTier::Kinematic | FlightTier::SteadyFlight => {
                let (u, w) = self.steady(command, depth_m);
                (self.u_mps, self.w_up_mps) = (u, w);
                StepSpeeds {
                    horizontal_mps: u,
                    down_mps: -w,
                }
            }
            FlightTier::DynamicFlight => self.integrate(command, depth_m, dt_s),
        }
    }

    /// Integrates (u, w) and the distances they cover over one step with the adaptive
    /// RK45 ([`crate::vehicle::flight::rk45`]): at an inflection the commanded pitch flips, the
    /// angle of attack is briefly near 1 rad and the lift transient lasts about a second,
    /// which a fixed step would either miss or go unstable on.
    fn integrate(&mut self, command: Command, depth_m: f64, dt_s: f64) -> StepSpeeds {
        let rhs = |_t: f64, y: &[f64; 4]| {
            let a = self.acceleration(command, [y[0], y[1]], depth_m - y[3]);
            [a[0], a[1], y[0], y[1]]
        };
        let tolerances = Tolerances {
            rtol: 1e-6,
            atol: 1e-9,
            first_step: dt_s.min(1.),
        };
        match rk45::integrate(rhs, [self.u_mps, self.w_up_mps, 0., 0.], &[0., dt_s], tolerances) {
            Ok((ys, _)) if ys.len() == 2 && ys[1].iter().all(|v| v.is_finite()) => {
                let y = ys[1];
                (self.u_mps, self.w_up_mps) = (y[0], y[1]);
                StepSpeeds {
                    horizontal_mps: (y[2] / dt_s).max(0.),
                    down_mps: -y[3] / dt_s,
                }
            }
            // Not expected; the steady glide keeps the run going rather than stopping it.
            _ => {
                let (u, w) = self.steady(command, depth_m);
                (self.u_mps, self.w_up_mps) = (u, w);
                StepSpeeds {
                    horizontal_mps: u,
                    down_mps: -w,
                }
            }
        }
    }

    /// d(u, w)/dt of the dynamic model for a command (no stall, as gliderflight's default);
    /// at the surface the velocity relaxes with a 5 s time scale.
    fn acceleration(&self, command: Command, y: [f64; 2], depth_m: f64) -> [f64; 2] {
        let Some(sign) = command.sign() else {
            return [-y[0] / 5., -y[1] / 5.];
        };
        let (pitch, fbg) = self.cfg.forcing(sign, depth_m);
        let c = &self.cfg.coefficients;
        let m = inverted_mass_matrix(c.mg_kg, self.cfg.k1, self.cfg.k2, pitch);
        acceleration(c, pitch, fbg, self.cfg.density_kgm3, m, y, |_| 1.)
    }

    /// The bottom inflection at `depth_m`: the pump moves 2 V against the ambient pressure.
    pub(crate) fn inflect_at_bottom(&mut self, depth_m: f64) {
        let pressure_pa = self.cfg.density_kgm3 * G_MPS2 * depth_m.max(0.);
        self.pump_work_j += pressure_pa * 2. * self.cfg.pump_cc * 1e-6;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(tier: FlightTier) -> FlightModel {
        FlightModel::new(&FlightVehicle::slocum(tier)).unwrap()
    }

    #[test]
    fn kinematic_tier_has_no_flight_model() {
        assert!(FlightModel::new(&FlightVehicle::slocum(FlightTier::Kinematic)).is_none());
    }

    #[test]
    fn steady_glide_dives_and_climbs_at_slocum_speeds() {
        let mut m = model(FlightTier::SteadyFlight);
        let down = m.advance(Command::Dive, 10., 10.);
        let up = m.advance(Command::Climb, 10., 10.);
        for s in [down, up] {
            assert!((0.2..0.45).contains(&s.horizontal_mps), "{s:?}");
        }
        assert!((0.08..0.25).contains(&down.down_mps), "{down:?}");
        assert!((-0.25..-0.08).contains(&up.down_mps), "{up:?}");
    }

    #[test]
    fn dynamic_glide_starts_from_rest_and_settles_on_the_steady_glide() {
        let mut d = model(FlightTier::DynamicFlight);
        let first = d.advance(Command::Dive, 5., 10.);
        let steady = model(FlightTier::SteadyFlight).advance(Command::Dive, 5., 10.);
        assert!(first.down_mps < steady.down_mps, "{first:?} vs {steady:?}");
        let mut last = first;
        for _ in 0..60 {
            last = d.advance(Command::Dive, 5., 10.);
        }
        // The steady glide's α is interpolated on the 0.6° table, so they agree to ~1e-4.
        assert!((last.down_mps - steady.down_mps).abs() < 5e-4, "{last:?} vs {steady:?}");
        assert!(
            (last.horizontal_mps - steady.horizontal_mps).abs() < 5e-4,
            "{last:?} vs {steady:?}"
        );
        // At the surface it comes to rest.
        for _ in 0..10 {
            d.advance(Command::Surface, 0., 10.);
        }
        assert!(d.u_mps.abs() < 1e-6 && d.w_up_mps.abs() < 1e-6);
    }

    #[test]
    fn pump_work_is_pressure_times_pumped_volume() {
        let mut m = model(FlightTier::SteadyFlight);
        m.inflect_at_bottom(100.);
        let cfg = FlightVehicle::slocum(FlightTier::SteadyFlight);
        let want = cfg.density_kgm3 * G_MPS2 * 100. * 2. * cfg.pump_cc * 1e-6;
        assert!((m.pump_work_j() - want).abs() < 1e-12);
    }
}
