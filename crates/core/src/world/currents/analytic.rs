//! Analytic current generators. Each is a closed-form u/v(x, y, z, t) defined in the
//! [`LocalFrame`](crate::foundation::geo::LocalFrame) at its `center` (x east, y north, metres; z depth positive down;
//! t seconds since the mission epoch). They double as known-answer fixtures and can be
//! frozen onto a grid with [`AnalyticCurrent::materialize`].

use serde::{Deserialize, Serialize};

use super::gridded::GriddedCurrent;
use crate::foundation::geo::GeoPoint;
use crate::foundation::grid::{Axes4, Field4, GridError, SupportPolicy};
use crate::foundation::provenance::Provenance;

/// An analytic current, as written in an episode (`"generator": "<name>"`).
///
/// (A variant with no members is `{}`, so that it refuses members beside its tag:
/// see [`crate::foundation::json_path::from_str_strict`].)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "generator", rename_all = "snake_case", deny_unknown_fields)]
pub enum AnalyticCurrent {
    /// No current anywhere.
    Off {},
    /// The same current everywhere: u = u_mps, v = v_mps.
    Uniform {
        /// Eastward current (m/s).
        u_mps: f64,
        /// Northward current (m/s).
        v_mps: f64,
    },
    /// Linear horizontal shear: u = u0_mps + du_dy_per_s · y, v = 0, with y the
    /// northward distance (m) from `center`.
    LinearShear {
        /// Origin of y.
        center: GeoPoint,
        /// Eastward current at y = 0 (m/s).
        u0_mps: f64,
        /// Shear du/dy (1/s).
        du_dy_per_s: f64,
    },
    /// Depth-shear reversal: (u_upper, v_upper) near the surface turning into the
    /// opposite current scaled by `lower_ratio` at depth, through a shear layer of
    /// half-thickness h = `transition_m` centred on `reversal_depth_m`:
    /// u(z) = u_upper·[(1 − r)/2 − (1 + r)/2·tanh((z − z_r)/h)] (a step when h = 0).
    DepthShearReversal {
        /// Eastward current above the reversal depth (m/s).
        u_upper_mps: f64,
        /// Northward current above the reversal depth (m/s).
        v_upper_mps: f64,
        /// Depth of the reversal (m).
        reversal_depth_m: f64,
        /// Magnitude of the lower layer relative to the upper (1 = exact reversal).
        lower_ratio: f64,
        /// Half-thickness of the shear layer (m); 0 for a sharp interface.
        #[serde(default)]
        transition_m: f64,
    },
    /// Gaussian eddy: azimuthal speed V(r) = max_speed · (r/R) · exp((1 − r²/R²)/2),
    /// peaking at r = R; anticlockwise when `anticlockwise`, decaying with depth as
    /// exp(−z/depth_efold_m) when given.
    GaussianEddy {
        /// Eddy centre.
        center: GeoPoint,
        /// Radius of maximum speed (m).
        radius_m: f64,
        /// Peak azimuthal speed (m/s).
        max_speed_mps: f64,
        /// Rotation sense (northern-hemisphere cyclones are anticlockwise).
        anticlockwise: bool,
        /// e-folding depth (m); `None` for depth-independent.
        depth_efold_m: Option<f64>,
    },
    /// Rankine vortex: solid-body rotation V = max_speed · r/R inside R, V = max_speed · R/r outside.
    RankineEddy {
        /// Eddy centre.
        center: GeoPoint,
        /// Core radius (m).
        radius_m: f64,
        /// Speed at the core edge (m/s).
        max_speed_mps: f64,
        /// Rotation sense.
        anticlockwise: bool,
        /// e-folding depth (m); `None` for depth-independent.
        depth_efold_m: Option<f64>,
    },
    /// Front-parallel jet: speed max_speed · exp(−(d/W)²) along `direction_deg`
    /// (clockwise from north), with d the distance (m) from the jet axis through `center`.
    Jet {
        /// A point on the jet axis.
        center: GeoPoint,
        /// Flow direction (degrees clockwise from north).
        direction_deg: f64,
        /// e-folding half-width W (m).
        width_m: f64,
        /// Core speed (m/s).
        max_speed_mps: f64,
        /// e-folding depth (m); `None` for depth-independent.
        depth_efold_m: Option<f64>,
    },
    /// Tidal oscillation: u = u_amp · cos(ωt − phase_u), v = v_amp · cos(ωt − phase_v), ω = 2π/period.
    Tidal {
        /// Eastward amplitude (m/s).
        u_amp_mps: f64,
        /// Northward amplitude (m/s).
        v_amp_mps: f64,
        /// Period (s); 44 712 s for M2.
        period_s: f64,
        /// Phase of u (degrees).
        phase_u_deg: f64,
        /// Phase of v (degrees).
        phase_v_deg: f64,
    },
    /// Parcels' moving eddy: u = u_g + (u0 − u_g) cos(f t), v = −(u0 − u_g) sin(f t).
    MovingEddy {
        /// Initial speed u0 (m/s).
        u0_mps: f64,
        /// Geostrophic drift u_g (m/s).
        ug_mps: f64,
        /// Coriolis parameter f (1/s).
        f_per_s: f64,
    },
    /// Parcels' decaying moving eddy: u = u_g e^(−γ_g t) + (u0 − u_g) e^(−γ t) cos(f t),
    /// v = −(u0 − u_g) e^(−γ t) sin(f t).
    DecayingMovingEddy {
        /// Initial speed u0 (m/s).
        u0_mps: f64,
        /// Geostrophic drift u_g (m/s).
        ug_mps: f64,
        /// Coriolis parameter f (1/s).
        f_per_s: f64,
        /// Inertial decay rate γ (1/s).
        gamma_per_s: f64,
        /// Geostrophic decay rate γ_g (1/s).
        gamma_g_per_s: f64,
    },
    /// The sum of several currents.
    Sum {
        /// Components.
        parts: Vec<AnalyticCurrent>,
    },
    /// Two layers joined by a shear layer: upper·(1 − s) + lower·s with
    /// s(z) = (1 + tanh((z − interface)/h))/2, h = `transition_m` (a step when 0).
    Layered {
        /// Current near the surface.
        upper: Box<AnalyticCurrent>,
        /// Current at depth.
        lower: Box<AnalyticCurrent>,
        /// Depth of the interface (m).
        interface_depth_m: f64,
        /// Half-thickness of the shear layer (m).
        transition_m: f64,
    },
}

/// A parameter that makes a generator meaningless.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("current generator `{generator}`: parameter `{parameter}` = {value} {reason}")]
pub struct GeneratorError {
    /// Generator name.
    pub generator: &'static str,
    /// Offending parameter.
    pub parameter: &'static str,
    /// Its value.
    pub value: f64,
    /// Why it is refused.
    pub reason: &'static str,
}

impl AnalyticCurrent {
    /// Samples the generator everywhere on `axes`, producing a frozen gridded current
    /// whose provenance names this generator.
    pub fn materialize(&self, axes: Axes4, policy: SupportPolicy) -> Result<GriddedCurrent, MaterializeError> {
        let c = self.compile()?;
        let u = Field4::from_fn("current u", axes.clone(), |p, z, t| c.velocity(p, z, t)[0])?;
        let v = Field4::from_fn("current v", axes.clone(), |p, z, t| c.velocity(p, z, t)[1])?;
        Ok(GriddedCurrent::new(
            axes,
            u.values,
            v.values,
            policy,
            Provenance::derived(
                "sampled onto the current grid",
                vec![Provenance::generator("analytic_current", self)],
            ),
        )?)
    }
}

/// Errors freezing an analytic current onto a grid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterializeError {
    /// The generator parameters are invalid.
    #[error(transparent)]
    Generator(#[from] GeneratorError),
    /// The target grid is invalid.
    #[error(transparent)]
    Grid(#[from] GridError),
}
