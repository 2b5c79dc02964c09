//! The sealed planner view: a [`PlannerView`] as a file, what an outside planner (a
//! process, a page worker, a Python function) receives. It holds exactly what the
//! in-process view holds — mission, preflight, the mission grid's depths and cell classes,
//! masks, the planner-visible currents with their support, prior, uncertainty, sampling
//! value, segments, the evaluation lattice's geometry and kernel (not its values), QC
//! limits — and nothing from which the hidden reference can be read or regenerated: no
//! reference values, no provenance of the environment (an OSSE's generator parameters
//! and seed are the reference), and the currents' provenance without its generators'
//! parameters ([`CurrentSpec::for_planners`]). It carries its own digest over its
//! canonical JSON.
//!
//! The boundary is the type: [`SealedView::of`] takes only a [`PlannerView`], which has no
//! path to the reference, so the file cannot depend on it
//! (`tests/tests/planner_view.rs` swaps the reference and finds the same bytes).

use serde::{Deserialize, Serialize};

use crate::foundation::canonical::{CanonicalError, digest, to_canonical_file};
use crate::foundation::geo::{BoundingBox, GeoPoint};
use crate::foundation::grid::GridGeometry;
use crate::planning::planners::PlannerView;
use crate::science::environment::{Kernel, Lattice, ObjectiveKind, QcSpec, ScalarField};
use crate::vehicle::mission::{GliderPreflight, MissionSpec};
use crate::world::bathymetry::{Bathymetry, MaskSpec, OperationalMasks, PointClass};
use crate::world::currents::CurrentSpec;

/// Format tag of a sealed planner view.
pub const PLANNER_VIEW_FORMAT: &str = "glider-range-planner-view/1";

/// Class of a mission-grid node, as [`SealedView::cell_class`] codes it.
pub const CELL_CLASSES: [&str; 5] = ["ocean", "shallow", "land", "no_go", "out_of_domain"];

/// One named segment: the cells it holds (row-major, longitude fastest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SealedSegment {
    /// Name used in reports.
    pub name: String,
    /// Indices of the cells in the segment.
    pub cells: Vec<u32>,
}

/// A target region every route must visit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SealedTarget {
    /// Region name.
    pub name: String,
    /// Its centroid.
    pub at: GeoPoint,
}

/// The task decomposition on the mission grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SealedSegments {
    /// Grid the cell indices refer to (the mission grid).
    pub geometry: GridGeometry,
    /// Segments for reporting.
    pub segments: Vec<SealedSegment>,
    /// Per glider (fleet order): the cells its planner may use, or `null` for all.
    pub allowed: Vec<Option<Vec<u32>>>,
    /// Targets, in track order.
    pub targets: Vec<SealedTarget>,
}

/// The evaluation's declared objective, without any value of the truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SealedObjective {
    /// Objective kind.
    pub kind: ObjectiveKind,
    /// Where the reconstruction is scored (positions only).
    pub lattice: Lattice,
    /// The evaluator's kernel: how observations spread.
    pub kernel: Kernel,
}

/// Everything a planner may see, as a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SealedView {
    /// [`PLANNER_VIEW_FORMAT`].
    pub format: String,
    /// `sha256:` of this view's canonical JSON with `digest` empty.
    pub digest: String,
    /// Analysis domain.
    pub domain: BoundingBox,
    /// Mission: clock, fleet (deployment, recovery, vehicle, dive policy), waypoint
    /// defaults, sensor schedule and noise.
    pub mission: MissionSpec,
    /// Straight-line separation, no-current lower bound and slack per glider.
    pub preflight: Vec<GliderPreflight>,
    /// Seabed depth on the mission grid, with its provenance (m, positive down).
    pub bathymetry: Bathymetry,
    /// Shallow threshold and no-go polygons.
    pub masks: MaskSpec,
    /// Class of each mission-grid node (row-major), coded as [`CELL_CLASSES`].
    pub cell_class: Vec<u8>,
    /// The currents a planner may use, with their time/depth support.
    pub currents: CurrentSpec,
    /// Scalar variable of the science objective and its units.
    pub variable: String,
    /// Its units.
    pub units: String,
    /// Planner prior.
    pub prior: ScalarField,
    /// Prior uncertainty σ (variable units).
    pub uncertainty: ScalarField,
    /// Sampling value V (0..1).
    pub sampling_value: ScalarField,
    /// The declared objective (lattice geometry and kernel).
    pub objective: SealedObjective,
    /// QC limits the sensor's observations are checked against.
    pub qc: QcSpec,
    /// Segments, per-glider search masks and targets.
    pub segments: SealedSegments,
}

/// Class codes of every node of `bathy`'s grid (row-major), as [`CELL_CLASSES`].
pub fn cell_classes(bathy: &Bathymetry, masks: &OperationalMasks) -> Vec<u8> {
    let g = bathy.geometry();
    let mut out = Vec::with_capacity(g.cells());
    for j in 0..g.lat.len {
        for i in 0..g.lon.len {
            let c = match g.node(i, j).to_lonlat("node") {
                Ok(q) => masks.classify(bathy, q),
                Err(_) => PointClass::OutOfDomain,
            };
            out.push(match c {
                PointClass::Ocean => 0,
                PointClass::Shallow => 1,
                PointClass::Land => 2,
                PointClass::NoGo(_) => 3,
                PointClass::OutOfDomain => 4,
            });
        }
    }
    out
}

fn indices(mask: &[bool]) -> Vec<u32> {
    mask.iter()
        .enumerate()
        .filter(|(_, m)| **m)
        .map(|(k, _)| k as u32)
        .collect()
}

impl SealedView {
    /// The file form of `view`, with the mission's `preflight`.
    pub fn of(view: &PlannerView<'_>, preflight: Vec<GliderPreflight>) -> Result<Self, CanonicalError> {
        let s = view.segments;
        let mut out = Self {
            format: PLANNER_VIEW_FORMAT.to_owned(),
            digest: String::new(),
            domain: *view.domain,
            mission: view.mission.clone(),
            preflight,
            bathymetry: view.bathymetry.clone(),
            masks: view.masks.spec().clone(),
            cell_class: cell_classes(view.bathymetry, view.masks),
            currents: view.currents.spec().for_planners(),
            variable: view.variable.to_owned(),
            units: view.units.to_owned(),
            prior: view.prior.clone(),
            uncertainty: view.uncertainty.clone(),
            sampling_value: view.sampling_value.clone(),
            objective: SealedObjective {
                kind: view.objective.kind,
                lattice: view.objective.lattice.clone(),
                kernel: view.objective.kernel,
            },
            qc: *view.qc,
            segments: SealedSegments {
                geometry: s.geometry,
                segments: s
                    .segments
                    .iter()
                    .map(|g| SealedSegment {
                        name: g.name.clone(),
                        cells: indices(&g.mask),
                    })
                    .collect(),
                allowed: s.allowed.iter().map(|a| a.as_deref().map(indices)).collect(),
                targets: s
                    .targets
                    .iter()
                    .map(|(name, at)| SealedTarget {
                        name: name.clone(),
                        at: *at,
                    })
                    .collect(),
            },
        };
        out.digest = digest(&out)?;
        Ok(out)
    }

    /// The view of one glider of the fleet: the mission, preflight and segment allowance
    /// of that glider alone (a planner that plans gliders one by one sees no other's
    /// constraints), with its own digest; `None` when the fleet has no glider `id`.
    pub fn for_glider(&self, id: &str) -> Option<Self> {
        let k = self.mission.fleet.iter().position(|g| g.id == id)?;
        let mut out = self.clone();
        out.mission.fleet = vec![self.mission.fleet[k].clone()];
        out.preflight.retain(|p| p.glider_id == id);
        out.segments.allowed = vec![self.segments.allowed.get(k).cloned().flatten()];
        out.digest = String::new();
        out.digest = digest(&out).ok()?;
        Some(out)
    }

    /// The view as a file: canonical JSON and a newline.
    pub fn to_file(&self) -> Result<String, CanonicalError> {
        to_canonical_file(self)
    }
}
