//! Where a field came from: an analytic generator with its parameters, a source file
//! with its window, or a derivation from other provenances. Every gridded or analytic
//! field in the core carries one, and it travels into every artifact.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::foundation::geo::BoundingBox;

/// The origin of a field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Provenance {
    /// Produced by a generator in this crate.
    Generator {
        /// Generator name (e.g. `uniform`, `gaussian_eddy`, `front`).
        name: String,
        /// Generator parameters as written in the episode.
        params: serde_json::Value,
    },
    /// Read from a file.
    Source {
        /// Dataset or file name.
        source: String,
        /// Variable read.
        variable: String,
        /// Geographic window extracted, if any.
        window: Option<BoundingBox>,
        /// SHA-256 of the source file, if known.
        sha256: Option<String>,
        /// Licence and origin notes.
        notes: String,
        /// Attributes the import read, with their values (`units`, `positive`, ...).
        #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
        attributes: BTreeMap<String, String>,
        /// Each conversion applied, in order (`negated elevation to depth`, ...).
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        conversions: Vec<String>,
    },
    /// Derived from other fields by an operation.
    Derived {
        /// What was done (e.g. `bilinear resample to the mission grid`).
        operation: String,
        /// Inputs.
        from: Vec<Provenance>,
    },
}

impl Provenance {
    /// This provenance with the window cut from its source recorded (a file source's
    /// `window`); any other provenance as it is.
    pub fn with_window(self, window: BoundingBox) -> Self {
        match self {
            Self::Source {
                source,
                variable,
                sha256,
                notes,
                attributes,
                conversions,
                ..
            } => Self::Source {
                source,
                variable,
                window: Some(window),
                sha256,
                notes,
                attributes,
                conversions,
            },
            other => other,
        }
    }

    /// This provenance with every generator's parameters withheld (`null`), names, sources
    /// and derivations kept: what a planner may be told of a field's origin. An OSSE feeds
    /// its generators what it drew for the hidden truth (a seeded family moves the current's
    /// jet with the hidden front), so their parameters would tell the truth.
    ///
    /// ```
    /// use glider_core::foundation::provenance::Provenance;
    /// let p = Provenance::derived("gridded", vec![Provenance::generator("jet", &[29.6, -87.4])]);
    /// let Provenance::Derived { from, .. } = p.without_parameters() else { unreachable!() };
    /// assert!(matches!(&from[0], Provenance::Generator { name, params } if name == "jet" && params.is_null()));
    /// ```
    pub fn without_parameters(&self) -> Self {
        match self {
            Self::Generator { name, .. } => Self::Generator {
                name: name.clone(),
                params: serde_json::Value::Null,
            },
            Self::Derived { operation, from } => Self::Derived {
                operation: operation.clone(),
                from: from.iter().map(Self::without_parameters).collect(),
            },
            source => source.clone(),
        }
    }

    /// Provenance of a generator with JSON-serializable parameters.
    pub fn generator(name: &str, params: &impl Serialize) -> Self {
        Self::Generator {
            name: name.to_owned(),
            params: serde_json::to_value(params).unwrap_or(serde_json::Value::Null),
        }
    }

    /// Provenance of a derivation.
    pub fn derived(operation: &str, from: Vec<Provenance>) -> Self {
        Self::Derived {
            operation: operation.to_owned(),
            from,
        }
    }

    /// Records a conversion applied after import: appended to a source's list, or, for a
    /// generated or derived field, made a derivation of what it was.
    ///
    /// ```
    /// use glider_core::foundation::provenance::Provenance;
    /// let mut p = Provenance::generator("uniform", &1.0);
    /// p.record_conversion("shifted one day".into());
    /// assert!(matches!(p, Provenance::Derived { ref operation, .. } if operation == "shifted one day"));
    /// ```
    pub fn record_conversion(&mut self, what: String) {
        match self {
            Self::Source { conversions, .. } => conversions.push(what),
            _ => {
                let from = std::mem::replace(self, Self::derived("", Vec::new()));
                *self = Self::Derived {
                    operation: what,
                    from: vec![from],
                };
            }
        }
    }
}

/// Where one of the episode's frozen inputs came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputSource {
    /// The input's role: `bathymetry`, `currents` or `environment`.
    pub role: String,
    /// Its provenance, as the episode pack records it.
    pub provenance: Provenance,
}
