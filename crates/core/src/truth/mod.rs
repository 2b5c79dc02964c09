//! The evaluator's side of the information boundary: the sealed hidden reference, the
//! observation operator that samples it along executed trajectories, and the evaluator
//! that scores reconstructions against it.
//!
//! [`ReferenceField`] exposes no values outside this module: its sampler is
//! `pub(in crate::truth)`, so not even the core's own planners can call it.
//!
//! ```compile_fail,E0624
//! # use glider_core::environment::ReferenceField;
//! fn peek(r: &ReferenceField) {
//!     // There is no public accessor for the values of the hidden reference.
//!     let _ = r.sample(todo!(), 0.0, 0.0);
//! }
//! ```

pub mod evaluate;
pub mod observe;

use serde::{Deserialize, Serialize};

use crate::geo::LonLat;
use crate::grid::{Field4, GridError, SampleError, SupportPolicy};
use crate::provenance::Provenance;

/// The hidden reference scalar field of an OSSE. Constructible and serializable (episode
/// packs carry it), but readable only by the observation operator and the evaluator.
#[derive(Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ReferenceField {
    field: Field4,
    policy: SupportPolicy,
    provenance: Provenance,
}

impl core::fmt::Debug for ReferenceField {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        // Debug output must not leak values either.
        f.debug_struct("ReferenceField")
            .field("cells", &self.field.values.len())
            .field("provenance", &self.provenance)
            .finish_non_exhaustive()
    }
}

impl ReferenceField {
    /// Seals a field as the hidden reference.
    pub fn new(field: Field4, policy: SupportPolicy, provenance: Provenance) -> Result<Self, GridError> {
        field.validate("reference")?;
        Ok(Self {
            field,
            policy,
            provenance,
        })
    }

    /// Checks the sealed grid.
    pub fn validate(&self) -> Result<(), GridError> {
        self.field.validate("reference")
    }

    /// Where the reference came from (safe to show: it carries no values).
    pub fn provenance(&self) -> &Provenance {
        &self.provenance
    }

    #[inline]
    pub(in crate::truth) fn sample(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<f64, SampleError> {
        self.field.sample(p, depth_m, t_s, self.policy)
    }
}
