//! The evaluator's side of the information boundary: the sealed hidden reference.
//!
//! [`ReferenceField`] exposes no values outside the [`crate::science`] layer: its sampler
//! is `pub(in crate::science)`, so only the observation operator and the evaluator (and
//! the generators that make it) can call it, never a planner.
//!
//! ```compile_fail,E0624
//! # use glider_core::science::reference::ReferenceField;
//! fn peek(r: &ReferenceField) {
//!     // There is no public accessor for the values of the hidden reference.
//!     let _ = r.sample(todo!(), 0.0, 0.0);
//! }
//! ```

use serde::{Deserialize, Serialize};

use crate::foundation::geo::LonLat;
use crate::foundation::grid::{Field4, GridError, SampleError, SupportPolicy};
use crate::foundation::provenance::Provenance;

/// The hidden reference scalar field of an OSSE. Constructible and serializable (episode
/// packs carry it), but readable only by the observation operator and the evaluator.
#[derive(Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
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
    pub(in crate::science) fn sample(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<f64, SampleError> {
        self.field.sample(p, depth_m, t_s, self.policy)
    }
}
