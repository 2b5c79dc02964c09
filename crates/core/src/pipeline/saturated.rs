//! The reference paper's regime, reproduced: the frozen CSF and DSE with an evaluator and
//! prior under which every planner's skill lands near the paper's 0.965–0.967, so a user can
//! see the saturation and why it hides the differences between planners.
//!
//! The paper gives no kernel length or prior weight; it names "smooth fields, a strong
//! prior, noiseless observations, and broad kernel influence" as the most consistent
//! explanation of its saturated skill. Kernel and prior weight alone cannot reproduce it on
//! our episodes: their priors err by displaced features, an error with structure at the
//! feature's scale, and none of the kernels tried (6–100 km, 20–200 m, prior weight
//! 0.01–0.5) lifted the direct transit on CSF above its frozen 0.168. So the preset also makes the prior strong: the
//! reference plus one constant, the mean of the generated prior's error
//! ([`Environment::with_bias_only_prior`]; a bias per depth and time level is not enough,
//! because the DSE lattice's 150 m level lies below the 100 m dives). The observations were
//! already noiseless. Then the kernel [`SATURATED_KERNEL`] (300 km, 500 m, no time scale,
//! prior weight 8), calibrated on the direct transit and science A* at seed 1 to the
//! paper's target, gives 0.959–0.974 over the paper's 54 missions, mean 0.9657
//! (docs/benchmark.md): the skill is then about
//! 1 − W₀ / (W₀ + Σw), set by the prior weight against the summed observation weights, which
//! every route of similar length collects alike.
//!
//! The same edits in an experiment spec are `"prior_bias_only": true` and
//! `"kernel": SATURATED_KERNEL` (docs/experiment-spec.md), which the page's Science tab sets.

use crate::pipeline::episode::EpisodePack;
use crate::science::environment::{Environment, EnvironmentError, Kernel};

/// The evaluator kernel of the saturated regime.
pub const SATURATED_KERNEL: Kernel = Kernel {
    horizontal_scale_m: 300_000.0,
    vertical_scale_m: 500.0,
    time_scale_s: None,
    prior_weight: 8.0,
};

/// The saturated episodes, by id: each frozen episode's id with `-saturated`.
pub const SATURATED: [&str; 2] = ["csf-saturated", "dse-saturated"];

/// The frozen episode id a saturated id is made from (`csf-saturated` → `csf`).
pub fn base_of(id: &str) -> Option<&str> {
    id.strip_suffix("-saturated")
}

/// `pack` in the saturated regime: its prior the reference plus the prior's mean error, its
/// kernel [`SATURATED_KERNEL`], its id suffixed `-saturated`.
///
/// ```
/// use glider_core::pipeline::{episode::Episode, saturated};
/// # let json = include_str!("../../../../episodes/csf/episode.json");
/// let csf = Episode::from_json(json).unwrap();
/// let pack = saturated::saturate(csf.pack()).unwrap();
/// assert_eq!((pack.id.as_str(), pack.environment.objective.kernel), ("csf-saturated", saturated::SATURATED_KERNEL));
/// assert_eq!(saturated::base_of(&pack.id), Some("csf"));
/// ```
pub fn saturate(pack: &EpisodePack) -> Result<EpisodePack, EnvironmentError> {
    let mut env: Environment = pack.environment.with_bias_only_prior()?;
    env.objective.kernel = SATURATED_KERNEL;
    env.validate()?;
    let mut out = pack.clone();
    out.id = format!("{}-saturated", pack.id);
    out.title = format!("{} — the reference paper's saturated regime", pack.title);
    out.environment = env;
    Ok(out)
}
