//! The environment contract: a hidden reference scalar field (evaluator-only), the
//! planner-visible prior, uncertainty and sampling value, the declared objective
//! (evaluation lattice and reconstruction kernel), QC limits and provenance.
//!
//! The reference is stored here but sealed: [`ReferenceField`] has no public way to read
//! its values. Only the observation operator and the evaluator, in [`crate::science`],
//! can sample it. Planners see the other roles through
//! [`crate::planning::planners::PlannerView`], which has no path to the reference at all.

pub mod osse;

use serde::{Deserialize, Serialize};

use crate::foundation::geo::LonLat;
use crate::foundation::grid::{Field4, GridError, RegularAxis, SampleError, SupportPolicy};
use crate::foundation::names::UnknownName;
use crate::foundation::provenance::Provenance;
use crate::science::reference::ReferenceField;

/// A planner-visible scalar field with its out-of-support policy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ScalarField {
    /// Values on 4D axes.
    pub field: Field4,
    /// Out-of-support policy.
    pub policy: SupportPolicy,
}

impl ScalarField {
    /// Samples the field (linear in each axis).
    #[inline]
    pub fn sample(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<f64, SampleError> {
        self.field.sample(p, depth_m, t_s, self.policy)
    }

    /// This field and `other` sampled together: see [`FieldPair`].
    pub fn paired<'a>(&'a self, other: &'a ScalarField) -> FieldPair<'a> {
        FieldPair {
            fields: [self, other],
            shared: self.policy == other.policy && self.field.axes == other.field.axes,
        }
    }
}

/// Two scalar fields sampled at the same points (science A* reads the sampling value
/// and the uncertainty at every cell of its grid). Where they share axes and policy, as
/// the OSSE generators' roles do, the interpolation weights are formed once for both;
/// each value is the same as its own [`ScalarField::sample`].
#[derive(Debug, Clone, Copy)]
pub struct FieldPair<'a> {
    fields: [&'a ScalarField; 2],
    shared: bool,
}

impl FieldPair<'_> {
    /// Both values at one point, or an error if either field has none there.
    #[inline]
    pub fn sample(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<[f64; 2], SampleError> {
        let [a, b] = self.fields;
        if self.shared {
            let arrays = [a.field.values.as_slice(), b.field.values.as_slice()];
            Ok(a.field
                .axes
                .interpolate(p, depth_m, t_s, a.policy, arrays)?
                .unwrap_or([0.0; 2]))
        } else {
            Ok([a.sample(p, depth_m, t_s)?, b.sample(p, depth_m, t_s)?])
        }
    }

    /// [`FieldPair::sample`] at one position and `N` (depth, time) pairs, the horizontal
    /// stencil formed once where the fields share axes: each answer is what `sample`
    /// gives for its pair.
    #[inline]
    pub fn sample_column<const N: usize>(&self, p: LonLat, at: [(f64, f64); N]) -> [Result<[f64; 2], SampleError>; N] {
        let [a, b] = self.fields;
        if !self.shared {
            return at.map(|(z, t)| self.sample(p, z, t));
        }
        let arrays = [a.field.values.as_slice(), b.field.values.as_slice()];
        a.field
            .axes
            .interpolate_column(p, at, a.policy, arrays)
            .map(|r| r.map(|v| v.unwrap_or([0.0; 2])))
    }
}

/// What the evaluator scores.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum ObjectiveKind {
    /// Reconstruct the reference on the lattice from the prior and the observations.
    Reconstruction,
}

/// The evaluation lattice: a regular lon/lat grid at several depths, at one analysis time.
/// Points below the seabed are left out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Lattice {
    /// Longitudes (degrees).
    pub lon: RegularAxis,
    /// Latitudes (degrees).
    pub lat: RegularAxis,
    /// Depths (m).
    pub depths_m: Vec<f64>,
    /// Analysis time (s since the mission epoch).
    pub time_s: f64,
}

/// The distance-weighted local-kernel (Barnes-type) update used by the evaluator:
/// post = prior + Σ wᵢ dᵢ / (prior_weight + Σ wᵢ), with dᵢ the observation minus the prior
/// at the observation and wᵢ = exp(−½(Δh/Lh)² − ½(Δz/Lz)² − ½(Δt/Lt)²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Kernel {
    /// Horizontal length scale Lh (m).
    pub horizontal_scale_m: f64,
    /// Vertical length scale Lz (m).
    pub vertical_scale_m: f64,
    /// Time scale Lt (s); `None` ignores time separation.
    pub time_scale_s: Option<f64>,
    /// Weight of the prior against the summed observation weights (> 0 keeps far
    /// points at the prior).
    pub prior_weight: f64,
}

/// The declared scientific objective.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Objective {
    /// Kind of objective.
    pub kind: ObjectiveKind,
    /// Where skill is measured.
    pub lattice: Lattice,
    /// Reconstruction kernel.
    pub kernel: Kernel,
}

/// QC limits for observations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct QcSpec {
    /// Smallest plausible value.
    pub valid_min: f64,
    /// Largest plausible value.
    pub valid_max: f64,
}

/// Errors in an environment.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvironmentError {
    /// A role's grid is invalid.
    #[error("environment `{role}`: {source}")]
    Grid {
        /// Which role.
        role: &'static str,
        /// What is wrong.
        source: GridError,
    },
    /// A kernel, lattice or QC parameter is invalid.
    #[error("environment field `{field}` = {value}: {reason}")]
    BadValue {
        /// Dotted field path.
        field: &'static str,
        /// Value given.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The spec names an OSSE generator the registry does not hold.
    #[error(transparent)]
    UnknownGenerator(#[from] UnknownName),
    /// A generator's parameters are not of its shape.
    #[error("OSSE generator `{generator}`: {message}")]
    Params {
        /// The generator.
        generator: String,
        /// What is wrong, as the parser says it (names the field).
        message: String,
    },
}

/// The environment pack of an episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Scalar variable (e.g. `temperature`).
    pub variable: String,
    /// Its units (e.g. `degC`).
    pub units: String,
    reference: ReferenceField,
    /// Planner prior (the background the evaluator updates).
    pub prior: ScalarField,
    /// Prior uncertainty σ (variable units).
    pub uncertainty: ScalarField,
    /// Planner-visible sampling value V (dimensionless, 0..1).
    pub sampling_value: ScalarField,
    /// Declared objective.
    pub objective: Objective,
    /// QC limits.
    pub qc: QcSpec,
    /// How the environment was made.
    pub provenance: Provenance,
}

fn check(field: &'static str, value: f64, ok: bool, reason: &'static str) -> Result<(), EnvironmentError> {
    if ok {
        Ok(())
    } else {
        Err(EnvironmentError::BadValue { field, value, reason })
    }
}

impl Environment {
    /// Assembles and validates an environment.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        variable: String,
        units: String,
        reference: ReferenceField,
        prior: ScalarField,
        uncertainty: ScalarField,
        sampling_value: ScalarField,
        objective: Objective,
        qc: QcSpec,
        provenance: Provenance,
    ) -> Result<Self, EnvironmentError> {
        let env = Self {
            variable,
            units,
            reference,
            prior,
            uncertainty,
            sampling_value,
            objective,
            qc,
            provenance,
        };
        env.validate()?;
        Ok(env)
    }

    /// Checks every role and parameter.
    pub fn validate(&self) -> Result<(), EnvironmentError> {
        self.reference.validate().map_err(|source| EnvironmentError::Grid {
            role: "reference",
            source,
        })?;
        for (role, f) in [
            ("prior", &self.prior),
            ("uncertainty", &self.uncertainty),
            ("sampling_value", &self.sampling_value),
        ] {
            f.field
                .validate(role)
                .map_err(|source| EnvironmentError::Grid { role, source })?;
        }
        let k = &self.objective.kernel;
        let pos = |v: f64| v.is_finite() && v > 0.0;
        check(
            "objective.kernel.horizontal_scale_m",
            k.horizontal_scale_m,
            pos(k.horizontal_scale_m),
            "must be positive",
        )?;
        check(
            "objective.kernel.vertical_scale_m",
            k.vertical_scale_m,
            pos(k.vertical_scale_m),
            "must be positive",
        )?;
        if let Some(t) = k.time_scale_s {
            check("objective.kernel.time_scale_s", t, pos(t), "must be positive")?;
        }
        check(
            "objective.kernel.prior_weight",
            k.prior_weight,
            k.prior_weight.is_finite() && k.prior_weight >= 0.0,
            "must be ≥ 0",
        )?;
        let l = &self.objective.lattice;
        l.lon.validate("lattice.lon").map_err(|source| EnvironmentError::Grid {
            role: "lattice",
            source,
        })?;
        l.lat.validate("lattice.lat").map_err(|source| EnvironmentError::Grid {
            role: "lattice",
            source,
        })?;
        crate::foundation::grid::check_cells("lattice", &[l.lon.len, l.lat.len, l.depths_m.len()]).map_err(
            |source| EnvironmentError::Grid {
                role: "lattice",
                source,
            },
        )?;
        check(
            "objective.lattice.depths_m",
            l.depths_m.len() as f64,
            !l.depths_m.is_empty() && l.depths_m.iter().all(|d| d.is_finite() && *d >= 0.0),
            "needs at least one finite depth ≥ 0",
        )?;
        check(
            "objective.lattice.time_s",
            l.time_s,
            l.time_s.is_finite(),
            "must be finite",
        )?;
        check(
            "qc.valid_max",
            self.qc.valid_max,
            self.qc.valid_min.is_finite() && self.qc.valid_max.is_finite() && self.qc.valid_min < self.qc.valid_max,
            "must exceed a finite qc.valid_min",
        )?;
        Ok(())
    }

    /// The sealed reference (no values are readable through it outside the evaluator).
    pub fn reference(&self) -> &ReferenceField {
        &self.reference
    }

    /// The same environment with another reference: the knob the information-boundary
    /// test turns to show that plans and trajectories do not depend on the reference.
    pub fn with_reference(mut self, reference: ReferenceField) -> Result<Self, EnvironmentError> {
        self.reference = reference;
        self.validate()?;
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::geo::GeoPoint;
    use crate::foundation::grid::{Axes4, GridGeometry, PointsAxis, Support};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn field(values: impl Fn(usize) -> f32, lon_step: f64, support: Support) -> ScalarField {
        let axes = Axes4 {
            time_s: PointsAxis::new("time", vec![0.0, 3600.0]).unwrap(),
            depth_m: PointsAxis::new("depth", vec![0.0, 20.0, 100.0]).unwrap(),
            geometry: GridGeometry {
                lon: RegularAxis::new("lon", -88.0, lon_step, 4).unwrap(),
                lat: RegularAxis::new("lat", 29.0, 0.1, 3).unwrap(),
            },
        };
        let n = 2 * 3 * 4 * 3;
        ScalarField {
            field: Field4::new("f", axes, (0..n).map(values).collect()).unwrap(),
            policy: SupportPolicy {
                time: Support::Clamp,
                depth: Support::Clamp,
                horizontal: support,
            },
        }
    }

    /// Two fields on shared axes with strict horizontal support, a NaN node in the second.
    fn strict_pair() -> (ScalarField, ScalarField) {
        let a = field(|k| ((k * 37) % 101) as f32 * 0.01, 0.1, Support::Error);
        let mut b = field(|k| 2.0 + ((k * 11) % 23) as f32 * 0.1, 0.1, Support::Error);
        b.field.values[5] = f32::NAN;
        (a, b)
    }

    #[test]
    fn a_pair_samples_each_field_as_it_samples_alone() {
        let (a, b) = strict_pair();
        // Shared axes (one set of weights), then other axes and then another policy (each
        // sampled on its own): the same values either way, and an error where either has one.
        let other_axes = field(|k| k as f32, 0.05, Support::Error);
        let other_policy = field(|k| 2.0 + ((k * 11) % 23) as f32 * 0.1, 0.1, Support::Zero);
        let points = [
            (-87.93, 29.04),
            (-87.8, 29.1),
            (-88.0, 29.0),
            (-87.71, 29.19),
            (-87.5, 29.1),
            (-88.0, 29.05),
        ];
        for second in [&b, &other_axes, &other_policy] {
            let pair = a.paired(second);
            for &(lon, lat) in &points {
                let p = GeoPoint::new(lon, lat).to_lonlat("p").unwrap();
                for (z, t) in [(0.0, 0.0), (13.0, 900.0), (150.0, 4000.0)] {
                    let alone = (a.sample(p, z, t), second.sample(p, z, t));
                    match (pair.sample(p, z, t), alone) {
                        (Ok([u, v]), (Ok(x), Ok(y))) => {
                            assert_eq!((u.to_bits(), v.to_bits()), (x.to_bits(), y.to_bits()));
                        }
                        (Err(_), (x, y)) => assert!(x.is_err() || y.is_err(), "{lon} {lat} {z} {t}"),
                        (got, want) => panic!("{got:?} against {want:?} at {lon} {lat} {z} {t}"),
                    }
                }
            }
        }
        // The NaN node and the point off the grid are errors of the shared pair.
        let pair = a.paired(&b);
        let at = |lon: f64, lat: f64| GeoPoint::new(lon, lat).to_lonlat("p").unwrap();
        assert!(b.sample(at(-87.93, 29.04), 0.0, 0.0).is_err());
        assert!(pair.sample(at(-87.93, 29.04), 0.0, 0.0).is_err());
        assert!(pair.sample(at(-87.5, 29.1), 0.0, 0.0).is_err());
        // Off the grid of two fields that are zero there, shared: zero, as each alone.
        let za = field(|k| k as f32, 0.1, Support::Zero);
        let zb = field(|k| 1.0 + k as f32, 0.1, Support::Zero);
        assert_eq!(za.sample(at(-87.5, 29.1), 0.0, 0.0).unwrap(), 0.0);
        assert_eq!(za.paired(&zb).sample(at(-87.5, 29.1), 0.0, 0.0).unwrap(), [0.0, 0.0]);
        let inside = at(-87.85, 29.15);
        let alone = [
            za.sample(inside, 20.0, 0.0).unwrap(),
            zb.sample(inside, 20.0, 0.0).unwrap(),
        ];
        assert_eq!(za.paired(&zb).sample(inside, 20.0, 0.0).unwrap(), alone);
    }

    /// A column of (depth, time) pairs at one position gives, pair by pair, what the
    /// pair's own sample gives: the same bits, an error where it errs, and zero outside a
    /// zero-support time axis even where the position is off a strict horizontal grid
    /// (the stencil, formed lazily, is never asked for there).
    #[test]
    fn a_column_samples_each_pair_as_it_samples_alone() {
        let (a, b) = strict_pair();
        let za = field(|k| k as f32, 0.1, Support::Zero);
        let zb = field(|k| 1.0 + ((k * 7) % 13) as f32, 0.1, Support::Zero);
        let mut zero_time = field(|k| 1.0 + k as f32, 0.1, Support::Error);
        zero_time.policy.time = Support::Zero;
        let mut zero_time_a = a.clone();
        zero_time_a.policy.time = Support::Zero;
        let at = [
            (0.0, 0.0),
            (13.0, 900.0),
            (150.0, 4000.0),
            (20.0, 3600.0),
            (60.0, -10.0),
        ];
        let same = |x: &Result<[f64; 2], SampleError>, y: &Result<[f64; 2], SampleError>| match (x, y) {
            (Ok([u, v]), Ok([p, q])) => (u.to_bits(), v.to_bits()) == (p.to_bits(), q.to_bits()),
            (Err(e), Err(f)) => e == f,
            _ => false,
        };
        // Shared pairs only (a pair on other axes samples each field alone): strict and
        // zero horizontal support, zero-support time.
        for (first, second) in [(&a, &b), (&za, &zb), (&zero_time_a, &zero_time)] {
            let pair = first.paired(second);
            assert!(pair.shared);
            for (lon, lat) in [
                (-87.93, 29.04),
                (-87.8, 29.1),
                (-88.0, 29.0),
                (-87.71, 29.19),
                (-87.5, 29.1),
            ] {
                let p = GeoPoint::new(lon, lat).to_lonlat("p").unwrap();
                let column = pair.sample_column(p, at);
                for (got, &(z, t)) in column.iter().zip(&at) {
                    let want = pair.sample(p, z, t);
                    assert!(same(got, &want), "{got:?} against {want:?} at {lon} {lat} {z} {t}");
                }
            }
        }
        // Off the grid: before the first time, zero; inside the time support, an error.
        let off = GeoPoint::new(-87.5, 29.1).to_lonlat("p").unwrap();
        let column = zero_time_a
            .paired(&zero_time)
            .sample_column(off, [(0.0, -10.0), (0.0, 0.0)]);
        assert_eq!(column[0], Ok([0.0, 0.0]));
        assert!(column[1].is_err());
    }
}
