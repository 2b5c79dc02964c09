//! The prior's error level and shape: a prior made from the reference by scaling the
//! science stage's own prior error, `prior_e = reference + e·(prior − reference)`, with the
//! uncertainty the planners see scaled alike, `σ_e = e·σ`; or by keeping only the error's
//! mean, `prior_b = reference + mean(prior − reference)` over every node: a prior with all of
//! the reference's structure and one constant bias, the "strong prior" the reference paper
//! names as a cause of its saturated skill. (The mean per depth and time level is not
//! enough: where the lattice lies below the dives, a level's bias is never observed.) Level 1 is the stage's prior
//! unchanged, 0 a perfect prior (skill is then undefined: there is nothing to correct), 2
//! twice its error. This is the Science tab's forecast-error knob, as the Currents tab's
//! is [`crate::world::currents::ForecastSpec`]; it lives in the science layer because it
//! reads the sealed reference, and what it gives planners is a prior, never the
//! reference: with the stage's prior unknown to them, `prior_e` does not give it back.

use crate::foundation::grid::Field4;
use crate::foundation::provenance::Provenance;
use crate::science::environment::{Environment, EnvironmentError, ScalarField};

/// Largest accepted prior error level.
pub const MAX_PRIOR_ERROR: f64 = 5.0;

impl Environment {
    /// This environment with a prior that is the reference plus one constant, the mean of
    /// the stage's prior error over every node (see the module doc). The uncertainty and
    /// sampling value stay as they are.
    ///
    /// ```
    /// use glider_core::pipeline::episode::Episode;
    /// # let json = include_str!("../../../../episodes/csf/episode.json");
    /// let env = Episode::from_json(json).unwrap().environment().clone();
    /// let biased = env.with_bias_only_prior().unwrap();
    /// assert_ne!(biased.prior, env.prior);
    /// assert_eq!(biased.uncertainty, env.uncertainty);
    /// ```
    pub fn with_bias_only_prior(&self) -> Result<Self, EnvironmentError> {
        let prior = &self.prior;
        let reference = self.reference();
        let axes = &prior.field.axes;
        let mut truth = Vec::with_capacity(prior.field.values.len());
        axes.for_each_node(|p, z, t| truth.push(reference.sample(p, z, t).unwrap_or(f64::NAN)))
            .map_err(|source| EnvironmentError::Grid { role: "prior", source })?;
        let errors: Vec<f64> = prior
            .field
            .values
            .iter()
            .zip(&truth)
            .map(|(&b, &r)| f64::from(b) - r)
            .filter(|d| d.is_finite())
            .collect();
        #[allow(clippy::cast_precision_loss)]
        let bias = if errors.is_empty() {
            0.0
        } else {
            errors.iter().sum::<f64>() / errors.len() as f64
        };
        let mut values = prior.field.values.clone();
        for (v, &r) in values.iter_mut().zip(&truth) {
            #[allow(clippy::cast_possible_truncation)]
            if r.is_finite() {
                *v = (r + bias) as f32;
            }
        }
        let mut out = self.clone();
        out.prior.field = Field4::new("prior", axes.clone(), values)
            .map_err(|source| EnvironmentError::Grid { role: "prior", source })?;
        out.provenance = Provenance::derived(
            &format!("prior: the reference plus its prior's mean error, {bias:.6}"),
            vec![self.provenance.clone()],
        );
        out.validate()?;
        Ok(out)
    }

    /// This environment with its prior's error scaled by `level` (see the module doc).
    ///
    /// ```
    /// use glider_core::pipeline::episode::Episode;
    /// # let json = include_str!("../../../../episodes/csf/episode.json");
    /// let env = Episode::from_json(json).unwrap().environment().clone();
    /// assert_eq!(env.with_prior_error(1.0).unwrap().prior, env.prior);
    /// let doubled = env.with_prior_error(2.0).unwrap();
    /// assert_ne!(doubled.prior, env.prior);
    /// assert!(env.with_prior_error(f64::NAN).is_err());
    /// ```
    pub fn with_prior_error(&self, level: f64) -> Result<Self, EnvironmentError> {
        if !(level.is_finite() && (0.0..=MAX_PRIOR_ERROR).contains(&level)) {
            return Err(EnvironmentError::BadValue {
                field: "prior_error",
                value: level,
                reason: "must be between 0 and 5",
            });
        }
        #[allow(clippy::float_cmp)]
        if level == 1.0 {
            return Ok(self.clone());
        }
        let prior = &self.prior;
        let reference = self.reference();
        let grid = |source| EnvironmentError::Grid { role: "prior", source };
        let scaled = Field4::from_fn("prior", prior.field.axes.clone(), |p, z, t| {
            match (prior.sample(p, z, t), reference.sample(p, z, t)) {
                (Ok(b), Ok(r)) if b.is_finite() && r.is_finite() => r + level * (b - r),
                (Ok(b), _) => b,
                _ => f64::NAN,
            }
        })
        .map_err(grid)?;
        let mut sigma = self.uncertainty.field.clone();
        #[allow(clippy::cast_possible_truncation)]
        sigma.values.iter_mut().for_each(|v| *v *= level as f32);
        let mut out = self.clone();
        out.prior = ScalarField {
            field: scaled,
            policy: prior.policy,
        };
        out.uncertainty.field = sigma;
        out.provenance = Provenance::derived(
            &format!("prior error scaled by {level} against the reference, uncertainty alike"),
            vec![self.provenance.clone()],
        );
        out.validate()?;
        Ok(out)
    }
}
