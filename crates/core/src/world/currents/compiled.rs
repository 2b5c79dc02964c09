//! Analytic generators compiled for sampling: parameters validated, local frames and
//! trigonometry precomputed, and the closed-form velocities.

use super::analytic::{AnalyticCurrent, GeneratorError};
use crate::foundation::geo::{GeoPoint, LocalFrame, LonLat, rad_from_deg};

fn finite(generator: &'static str, parameter: &'static str, value: f64) -> Result<(), GeneratorError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GeneratorError {
            generator,
            parameter,
            value,
            reason: "is not finite",
        })
    }
}

fn positive(generator: &'static str, parameter: &'static str, value: f64) -> Result<(), GeneratorError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GeneratorError {
            generator,
            parameter,
            value,
            reason: "must be a positive number",
        })
    }
}

fn center_frame(generator: &'static str, c: GeoPoint) -> Result<LocalFrame, GeneratorError> {
    c.to_lonlat(generator).map(LocalFrame::new).map_err(|_| GeneratorError {
        generator,
        parameter: "center",
        value: c.lat_deg,
        reason: "is not a valid position",
    })
}

/// A generator compiled for sampling: parameters validated, frames precomputed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Compiled {
    Off,
    Uniform(f64, f64),
    LinearShear {
        frame: LocalFrame,
        u0: f64,
        k: f64,
    },
    Reversal {
        u: f64,
        v: f64,
        z_r: f64,
        ratio: f64,
        h: f64,
    },
    Vortex {
        frame: LocalFrame,
        r: f64,
        vmax: f64,
        sign: f64,
        efold: Option<f64>,
        gaussian: bool,
    },
    Jet {
        frame: LocalFrame,
        dir_e: f64,
        dir_n: f64,
        w: f64,
        vmax: f64,
        efold: Option<f64>,
    },
    Tidal {
        ua: f64,
        va: f64,
        omega: f64,
        pu: f64,
        pv: f64,
    },
    Moving {
        u0: f64,
        ug: f64,
        f: f64,
        gamma: f64,
        gamma_g: f64,
    },
    Sum(Vec<Compiled>),
    Layered {
        upper: Box<Compiled>,
        lower: Box<Compiled>,
        z_i: f64,
        h: f64,
    },
}

impl AnalyticCurrent {
    /// Validates parameters and precomputes what sampling needs.
    pub(crate) fn compile(&self) -> Result<Compiled, GeneratorError> {
        Ok(match self {
            Self::Off {} => Compiled::Off,
            Self::Uniform { u_mps, v_mps } => {
                finite("uniform", "u_mps", *u_mps)?;
                finite("uniform", "v_mps", *v_mps)?;
                Compiled::Uniform(*u_mps, *v_mps)
            }
            Self::LinearShear {
                center,
                u0_mps,
                du_dy_per_s,
            } => {
                finite("linear_shear", "u0_mps", *u0_mps)?;
                finite("linear_shear", "du_dy_per_s", *du_dy_per_s)?;
                Compiled::LinearShear {
                    frame: center_frame("linear_shear", *center)?,
                    u0: *u0_mps,
                    k: *du_dy_per_s,
                }
            }
            Self::DepthShearReversal {
                u_upper_mps,
                v_upper_mps,
                reversal_depth_m,
                lower_ratio,
                transition_m,
            } => {
                finite("depth_shear_reversal", "u_upper_mps", *u_upper_mps)?;
                finite("depth_shear_reversal", "v_upper_mps", *v_upper_mps)?;
                positive("depth_shear_reversal", "reversal_depth_m", *reversal_depth_m)?;
                finite("depth_shear_reversal", "lower_ratio", *lower_ratio)?;
                if !(transition_m.is_finite() && *transition_m >= 0.0) {
                    return Err(GeneratorError {
                        generator: "depth_shear_reversal",
                        parameter: "transition_m",
                        value: *transition_m,
                        reason: "must be ≥ 0",
                    });
                }
                Compiled::Reversal {
                    u: *u_upper_mps,
                    v: *v_upper_mps,
                    z_r: *reversal_depth_m,
                    ratio: *lower_ratio,
                    h: *transition_m,
                }
            }
            Self::GaussianEddy {
                center,
                radius_m,
                max_speed_mps,
                anticlockwise,
                depth_efold_m,
            }
            | Self::RankineEddy {
                center,
                radius_m,
                max_speed_mps,
                anticlockwise,
                depth_efold_m,
            } => {
                let gaussian = matches!(self, Self::GaussianEddy { .. });
                let name = if gaussian { "gaussian_eddy" } else { "rankine_eddy" };
                positive(name, "radius_m", *radius_m)?;
                finite(name, "max_speed_mps", *max_speed_mps)?;
                if let Some(e) = depth_efold_m {
                    positive(name, "depth_efold_m", *e)?;
                }
                Compiled::Vortex {
                    frame: center_frame(name, *center)?,
                    r: *radius_m,
                    vmax: *max_speed_mps,
                    sign: if *anticlockwise { 1.0 } else { -1.0 },
                    efold: *depth_efold_m,
                    gaussian,
                }
            }
            Self::Jet {
                center,
                direction_deg,
                width_m,
                max_speed_mps,
                depth_efold_m,
            } => {
                finite("jet", "direction_deg", *direction_deg)?;
                positive("jet", "width_m", *width_m)?;
                finite("jet", "max_speed_mps", *max_speed_mps)?;
                if let Some(e) = depth_efold_m {
                    positive("jet", "depth_efold_m", *e)?;
                }
                let dir = rad_from_deg(*direction_deg);
                Compiled::Jet {
                    frame: center_frame("jet", *center)?,
                    dir_e: libm::sin(dir),
                    dir_n: libm::cos(dir),
                    w: *width_m,
                    vmax: *max_speed_mps,
                    efold: *depth_efold_m,
                }
            }
            Self::Tidal {
                u_amp_mps,
                v_amp_mps,
                period_s,
                phase_u_deg,
                phase_v_deg,
            } => {
                finite("tidal", "u_amp_mps", *u_amp_mps)?;
                finite("tidal", "v_amp_mps", *v_amp_mps)?;
                positive("tidal", "period_s", *period_s)?;
                finite("tidal", "phase_u_deg", *phase_u_deg)?;
                finite("tidal", "phase_v_deg", *phase_v_deg)?;
                Compiled::Tidal {
                    ua: *u_amp_mps,
                    va: *v_amp_mps,
                    omega: 2.0 * core::f64::consts::PI / period_s,
                    pu: rad_from_deg(*phase_u_deg),
                    pv: rad_from_deg(*phase_v_deg),
                }
            }
            Self::MovingEddy {
                u0_mps,
                ug_mps,
                f_per_s,
            } => {
                finite("moving_eddy", "u0_mps", *u0_mps)?;
                finite("moving_eddy", "ug_mps", *ug_mps)?;
                finite("moving_eddy", "f_per_s", *f_per_s)?;
                Compiled::Moving {
                    u0: *u0_mps,
                    ug: *ug_mps,
                    f: *f_per_s,
                    gamma: 0.0,
                    gamma_g: 0.0,
                }
            }
            Self::DecayingMovingEddy {
                u0_mps,
                ug_mps,
                f_per_s,
                gamma_per_s,
                gamma_g_per_s,
            } => {
                for (p, v) in [
                    ("u0_mps", u0_mps),
                    ("ug_mps", ug_mps),
                    ("f_per_s", f_per_s),
                    ("gamma_per_s", gamma_per_s),
                    ("gamma_g_per_s", gamma_g_per_s),
                ] {
                    finite("decaying_moving_eddy", p, *v)?;
                }
                Compiled::Moving {
                    u0: *u0_mps,
                    ug: *ug_mps,
                    f: *f_per_s,
                    gamma: *gamma_per_s,
                    gamma_g: *gamma_g_per_s,
                }
            }
            Self::Sum { parts } => Compiled::Sum(parts.iter().map(Self::compile).collect::<Result<_, _>>()?),
            Self::Layered {
                upper,
                lower,
                interface_depth_m,
                transition_m,
            } => {
                positive("layered", "interface_depth_m", *interface_depth_m)?;
                if !(transition_m.is_finite() && *transition_m >= 0.0) {
                    return Err(GeneratorError {
                        generator: "layered",
                        parameter: "transition_m",
                        value: *transition_m,
                        reason: "must be ≥ 0",
                    });
                }
                Compiled::Layered {
                    upper: Box::new(upper.compile()?),
                    lower: Box::new(lower.compile()?),
                    z_i: *interface_depth_m,
                    h: *transition_m,
                }
            }
        })
    }
}

#[inline]
fn depth_factor(efold: Option<f64>, z: f64) -> f64 {
    efold.map_or(1.0, |e| libm::exp(-z.max(0.0) / e))
}

impl Compiled {
    /// (u, v) in m/s; analytic fields are defined everywhere.
    #[inline]
    pub(crate) fn velocity(&self, p: LonLat, z: f64, t: f64) -> [f64; 2] {
        match self {
            Self::Off => [0.0, 0.0],
            Self::Uniform(u, v) => [*u, *v],
            Self::LinearShear { frame, u0, k } => {
                let (_, y) = frame.to_local(p);
                [u0 + k * y, 0.0]
            }
            Self::Reversal { u, v, z_r, ratio, h } => {
                let shape = if *h > 0.0 {
                    0.5 * (1.0 - ratio) - 0.5 * (1.0 + ratio) * libm::tanh((z - z_r) / h)
                } else if z < *z_r {
                    1.0
                } else {
                    -ratio
                };
                [u * shape, v * shape]
            }
            Self::Vortex {
                frame,
                r,
                vmax,
                sign,
                efold,
                gaussian,
            } => {
                let (x, y) = frame.to_local(p);
                let rr = (x * x + y * y).sqrt();
                if rr == 0.0 {
                    return [0.0, 0.0];
                }
                let q = rr / r;
                let speed = if *gaussian {
                    vmax * q * libm::exp(0.5 * (1.0 - q * q))
                } else if q <= 1.0 {
                    vmax * q
                } else {
                    vmax / q
                };
                let s = sign * speed * depth_factor(*efold, z) / rr;
                // Anticlockwise rotation: velocity is the radius rotated +90°.
                [-s * y, s * x]
            }
            Self::Jet {
                frame,
                dir_e,
                dir_n,
                w,
                vmax,
                efold,
            } => {
                let (x, y) = frame.to_local(p);
                // Signed distance from the axis: component along the axis normal.
                let d = x * dir_n - y * dir_e;
                let s = vmax * libm::exp(-(d / w) * (d / w)) * depth_factor(*efold, z);
                [s * dir_e, s * dir_n]
            }
            Self::Tidal { ua, va, omega, pu, pv } => [ua * libm::cos(omega * t - pu), va * libm::cos(omega * t - pv)],
            Self::Moving {
                u0,
                ug,
                f,
                gamma,
                gamma_g,
            } => {
                let decay = libm::exp(-gamma * t);
                [
                    ug * libm::exp(-gamma_g * t) + (u0 - ug) * decay * libm::cos(f * t),
                    -(u0 - ug) * decay * libm::sin(f * t),
                ]
            }
            Self::Sum(parts) => parts.iter().fold([0.0, 0.0], |acc, c| {
                let v = c.velocity(p, z, t);
                [acc[0] + v[0], acc[1] + v[1]]
            }),
            Self::Layered { upper, lower, z_i, h } => {
                let s = if *h > 0.0 {
                    0.5 * (1.0 + libm::tanh((z - z_i) / h))
                } else if z < *z_i {
                    0.0
                } else {
                    1.0
                };
                let (a, b) = (upper.velocity(p, z, t), lower.velocity(p, z, t));
                [a[0] * (1.0 - s) + b[0] * s, a[1] * (1.0 - s) + b[1] * s]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::geo::GeoPoint;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const C: GeoPoint = GeoPoint::new(-88.0, 29.5);

    fn at(frame: &LocalFrame, x: f64, y: f64) -> LonLat {
        frame.from_local(x, y)
    }

    #[test]
    fn eddies_rotate_in_the_declared_sense_with_the_declared_profile() {
        let frame = LocalFrame::new(C.to_lonlat("c").unwrap());
        let g = AnalyticCurrent::GaussianEddy {
            center: C,
            radius_m: 10_000.0,
            max_speed_mps: 0.5,
            anticlockwise: true,
            depth_efold_m: None,
        }
        .compile()
        .unwrap();
        // East of an anticlockwise eddy the flow is northward with the peak speed at r = R.
        let v = g.velocity(at(&frame, 10_000.0, 0.0), 0.0, 0.0);
        assert!(v[0].abs() < 1e-12 && (v[1] - 0.5).abs() < 1e-12);
        let r = AnalyticCurrent::RankineEddy {
            center: C,
            radius_m: 10_000.0,
            max_speed_mps: 0.5,
            anticlockwise: false,
            depth_efold_m: Some(100.0),
        }
        .compile()
        .unwrap();
        // North of a clockwise vortex at 2R, 100 m deep: eastward, 0.5·(1/2)·e^-1.
        let v = r.velocity(at(&frame, 0.0, 20_000.0), 100.0, 0.0);
        assert!((v[0] - 0.25 * libm::exp(-1.0)).abs() < 1e-12 && v[1].abs() < 1e-12);
    }

    #[test]
    fn jet_flows_along_its_axis_and_decays_across_it() {
        let frame = LocalFrame::new(C.to_lonlat("c").unwrap());
        let j = AnalyticCurrent::Jet {
            center: C,
            direction_deg: 90.0,
            width_m: 5000.0,
            max_speed_mps: 1.0,
            depth_efold_m: None,
        }
        .compile()
        .unwrap();
        let core = j.velocity(at(&frame, 3000.0, 0.0), 0.0, 0.0);
        assert!((core[0] - 1.0).abs() < 1e-12 && core[1].abs() < 1e-12);
        let flank = j.velocity(at(&frame, 0.0, 5000.0), 0.0, 0.0);
        assert!((flank[0] - libm::exp(-1.0)).abs() < 1e-12);
    }

    #[test]
    fn tidal_and_shear_follow_their_formulas() {
        let t = AnalyticCurrent::Tidal {
            u_amp_mps: 0.2,
            v_amp_mps: 0.1,
            period_s: 44_712.0,
            phase_u_deg: 0.0,
            phase_v_deg: 90.0,
        }
        .compile()
        .unwrap();
        let p = C.to_lonlat("c").unwrap();
        let quarter = t.velocity(p, 0.0, 44_712.0 / 4.0);
        assert!(quarter[0].abs() < 1e-12 && (quarter[1] - 0.1).abs() < 1e-12);
        let frame = LocalFrame::new(p);
        let s = AnalyticCurrent::LinearShear {
            center: C,
            u0_mps: 0.1,
            du_dy_per_s: 1e-5,
        }
        .compile()
        .unwrap();
        assert!((s.velocity(at(&frame, 0.0, 10_000.0), 0.0, 0.0)[0] - 0.2).abs() < 1e-12);
    }

    #[test]
    fn bad_parameters_name_generator_and_parameter() {
        let e = AnalyticCurrent::GaussianEddy {
            center: C,
            radius_m: -1.0,
            max_speed_mps: 0.5,
            anticlockwise: true,
            depth_efold_m: None,
        }
        .compile()
        .unwrap_err();
        assert_eq!((e.generator, e.parameter), ("gaussian_eddy", "radius_m"));
        assert!(
            AnalyticCurrent::Uniform {
                u_mps: f64::NAN,
                v_mps: 0.0
            }
            .compile()
            .is_err()
        );
    }
}
