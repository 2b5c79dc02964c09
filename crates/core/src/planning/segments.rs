//! Segmentation: optional task decomposition of the mission grid into named regions that
//! constrain where each glider's planner may route, and that the score is reported by.
//!
//! Modes: `off`; `sectors` (equal angular sectors around a centre, one per glider or
//! shared); `corridor` (a buffer around a survey line); `targets` (regions every route
//! must visit, in order along the track); `reachable` (cells from which the recovery
//! point can still be reached in time); `partition` (one responsibility region per
//! glider: weighted Voronoi around each glider's track midpoint, or strips).

use serde::{Deserialize, Serialize};

use crate::foundation::geo::{GeoPoint, LocalFrame, LonLat, wrap_two_pi};
use crate::foundation::grid::GridGeometry;
use crate::vehicle::mission::MissionSpec;
use crate::world::bathymetry::{Bathymetry, OperationalMasks, PointClass};
use crate::world::currents::{CurrentField, CurrentModel};

/// A named polygon (degrees).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Name used in reports.
    pub name: String,
    /// Vertices in order; the ring closes itself.
    pub polygon: Vec<GeoPoint>,
}

/// How a partition assigns cells to gliders.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum PartitionMethod {
    /// Each cell to the glider whose track midpoint is nearest in travel time
    /// (distance divided by the glider's speed).
    Voronoi,
    /// Equal-width strips across the longitude axis, in order of the track midpoints.
    Strips,
}

/// The segmentation an episode declares.
///
/// (A variant with no members is `{}`, so that it refuses members beside its tag:
/// see [`crate::foundation::json_path::from_str_strict`].)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum SegmentSpec {
    /// No segmentation: the whole grid, one segment.
    Off {},
    /// `count` angular sectors around `center`; glider k may use sector `assign[k]`
    /// (all sectors when `assign` is empty).
    Sectors {
        /// Sector apex.
        center: GeoPoint,
        /// Number of equal sectors, clockwise from north.
        count: u32,
        /// Sector index per glider, in fleet order.
        #[serde(default)]
        assign: Vec<u32>,
    },
    /// A survey corridor: cells within `half_width_m` of the polyline `line`.
    Corridor {
        /// The survey line.
        line: Vec<GeoPoint>,
        /// Half-width of the corridor (m).
        half_width_m: f64,
    },
    /// Regions every route must visit; the rest of the grid stays open.
    Targets {
        /// Target regions.
        regions: Vec<Region>,
    },
    /// Cells a glider can pass through and still make recovery within the horizon at
    /// its speed over the mean currents.
    Reachable {},
    /// One responsibility region per glider.
    Partition {
        /// Assignment rule.
        method: PartitionMethod,
    },
}

impl Default for SegmentSpec {
    fn default() -> Self {
        Self::Off {}
    }
}

/// Errors building segments.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SegmentError {
    /// A parameter is meaningless.
    #[error("segments: {0}")]
    Bad(String),
}

/// One named region as a mask over the mission grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Name used in reports.
    pub name: String,
    /// Cell membership (row-major, longitude fastest).
    pub mask: Vec<bool>,
}

/// A compiled segmentation: the named segments, per-glider search masks, and targets.
#[derive(Debug, Clone, PartialEq)]
pub struct Segmentation {
    /// Grid the masks live on.
    pub geometry: GridGeometry,
    /// Segments for reporting.
    pub segments: Vec<Segment>,
    /// Per glider (fleet order): the cells its planner may use, or `None` for all.
    pub allowed: Vec<Option<Vec<bool>>>,
    /// Target regions every route must visit, as their centroids in track order.
    pub targets: Vec<(String, GeoPoint)>,
}

fn polygon_contains(poly: &[GeoPoint], lon: f64, lat: f64) -> bool {
    let mut inside = false;
    let mut j = poly.len() - 1;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[j]);
        if (a.lat_deg > lat) != (b.lat_deg > lat)
            && lon < (b.lon_deg - a.lon_deg) * (lat - a.lat_deg) / (b.lat_deg - a.lat_deg) + a.lon_deg
        {
            inside = !inside;
        }
        j = i;
    }
    inside
}

fn cells(geometry: &GridGeometry) -> impl Iterator<Item = (usize, GeoPoint, LonLat)> + '_ {
    (0..geometry.lat.len).flat_map(move |j| {
        (0..geometry.lon.len).map(move |i| {
            let p = geometry.node(i, j);
            let q = LonLat::new(
                crate::foundation::geo::rad_from_deg(p.lon_deg),
                crate::foundation::geo::rad_from_deg(p.lat_deg),
            );
            (j * geometry.lon.len + i, p, q)
        })
    })
}

/// Distance (m) from a point to a segment in a local frame.
fn to_segment_m(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (x, y) = (a.0 + t * dx - p.0, a.1 + t * dy - p.1);
    (x * x + y * y).sqrt()
}

fn midpoint(g: &crate::vehicle::mission::GliderSpec) -> GeoPoint {
    GeoPoint::new(
        0.5 * (g.deployment.lon_deg + g.recovery.lon_deg),
        0.5 * (g.deployment.lat_deg + g.recovery.lat_deg),
    )
}

impl Segmentation {
    /// Compiles a spec on the mission grid for a mission.
    pub fn new(
        spec: &SegmentSpec,
        bathy: &Bathymetry,
        masks: &OperationalMasks,
        currents: &CurrentModel,
        mission: &MissionSpec,
    ) -> Result<Self, SegmentError> {
        let geometry = *bathy.geometry();
        let n = geometry.cells();
        let gliders = mission.fleet.len();
        let whole = || Segment {
            name: "whole grid".into(),
            mask: vec![true; n],
        };
        let mut out = Self {
            geometry,
            segments: Vec::new(),
            allowed: vec![None; gliders],
            targets: Vec::new(),
        };
        match spec {
            SegmentSpec::Off {} => out.segments.push(whole()),
            SegmentSpec::Sectors { center, count, assign } => {
                if *count == 0 || (!assign.is_empty() && assign.len() != gliders) || assign.iter().any(|a| a >= count) {
                    return Err(SegmentError::Bad(format!(
                        "sectors need count ≥ 1 and one index below {count} per glider"
                    )));
                }
                let frame = LocalFrame::new(
                    center
                        .to_lonlat("sector centre")
                        .map_err(|e| SegmentError::Bad(e.to_string()))?,
                );
                let width = 2.0 * core::f64::consts::PI / f64::from(*count);
                let mut masks_by_sector = vec![vec![false; n]; *count as usize];
                for (k, _, q) in cells(&geometry) {
                    let (x, y) = frame.to_local(q);
                    let sector = ((wrap_two_pi(libm::atan2(x, y)) / width) as usize).min(*count as usize - 1);
                    masks_by_sector[sector][k] = true;
                }
                for (s, mask) in masks_by_sector.iter().enumerate() {
                    out.segments.push(Segment {
                        name: format!("sector {s}"),
                        mask: mask.clone(),
                    });
                }
                for (g, a) in assign.iter().enumerate() {
                    out.allowed[g] = Some(masks_by_sector[*a as usize].clone());
                }
            }
            SegmentSpec::Corridor { line, half_width_m } => {
                if line.len() < 2 || !(half_width_m.is_finite() && *half_width_m > 0.0) {
                    return Err(SegmentError::Bad(
                        "a corridor needs a line of two or more points and a positive half-width".into(),
                    ));
                }
                let pts: Vec<LonLat> = line
                    .iter()
                    .map(|p| p.to_lonlat("corridor"))
                    .collect::<Result<_, _>>()
                    .map_err(|e| SegmentError::Bad(e.to_string()))?;
                let frame = LocalFrame::new(pts[0]);
                let local: Vec<(f64, f64)> = pts.iter().map(|p| frame.to_local(*p)).collect();
                let mut mask = vec![false; n];
                for (k, _, q) in cells(&geometry) {
                    let p = frame.to_local(q);
                    mask[k] = local.windows(2).any(|w| to_segment_m(p, w[0], w[1]) <= *half_width_m);
                }
                out.segments.push(Segment {
                    name: "corridor".into(),
                    mask: mask.clone(),
                });
                out.allowed = vec![Some(mask); gliders];
            }
            SegmentSpec::Targets { regions } => {
                out.segments.push(whole());
                for r in regions {
                    if r.polygon.len() < 3 {
                        return Err(SegmentError::Bad(format!(
                            "target `{}` needs at least three vertices",
                            r.name
                        )));
                    }
                    let mask: Vec<bool> = cells(&geometry)
                        .map(|(_, p, _)| polygon_contains(&r.polygon, p.lon_deg, p.lat_deg))
                        .collect();
                    let (sum, count) = cells(&geometry)
                        .filter(|(k, _, _)| mask[*k])
                        .fold(((0.0, 0.0), 0.0), |((a, b), c), (_, p, _)| {
                            ((a + p.lon_deg, b + p.lat_deg), c + 1.0)
                        });
                    if count == 0.0 {
                        return Err(SegmentError::Bad(format!("target `{}` contains no grid cell", r.name)));
                    }
                    out.targets
                        .push((r.name.clone(), GeoPoint::new(sum.0 / count, sum.1 / count)));
                    out.segments.push(Segment {
                        name: r.name.clone(),
                        mask,
                    });
                }
            }
            SegmentSpec::Reachable {} => {
                for (g, glider) in mission.fleet.iter().enumerate() {
                    let mask = reachable::mask(&geometry, bathy, masks, currents, mission, glider);
                    out.segments.push(Segment {
                        name: format!("reachable by {}", glider.id),
                        mask: mask.clone(),
                    });
                    out.allowed[g] = Some(mask);
                }
            }
            SegmentSpec::Partition { method } => {
                let mids: Vec<GeoPoint> = mission.fleet.iter().map(midpoint).collect();
                let owner: Vec<usize> = match method {
                    PartitionMethod::Voronoi => {
                        let frames: Vec<(LocalFrame, f64)> = mission
                            .fleet
                            .iter()
                            .zip(&mids)
                            .map(|(g, m)| Ok((LocalFrame::new(m.to_lonlat("midpoint")?), g.vehicle.speed_mps)))
                            .collect::<Result<_, crate::foundation::geo::GeoError>>()
                            .map_err(|e| SegmentError::Bad(e.to_string()))?;
                        cells(&geometry)
                            .map(|(_, _, q)| {
                                let t = |(f, s): &(LocalFrame, f64)| {
                                    let (x, y) = f.to_local(q);
                                    (x * x + y * y).sqrt() / s
                                };
                                (0..frames.len())
                                    .min_by(|&a, &b| t(&frames[a]).total_cmp(&t(&frames[b])).then(a.cmp(&b)))
                                    .unwrap_or(0)
                            })
                            .collect()
                    }
                    PartitionMethod::Strips => {
                        let mut order: Vec<usize> = (0..gliders).collect();
                        order.sort_by(|&a, &b| mids[a].lon_deg.total_cmp(&mids[b].lon_deg).then(a.cmp(&b)));
                        let (w, e) = (geometry.lon.start, geometry.lon.end());
                        cells(&geometry)
                            .map(|(_, p, _)| {
                                let f = ((p.lon_deg - w) / (e - w)).clamp(0.0, 1.0);
                                order[((f * gliders as f64) as usize).min(gliders - 1)]
                            })
                            .collect()
                    }
                };
                for (g, glider) in mission.fleet.iter().enumerate() {
                    let mask: Vec<bool> = owner.iter().map(|&o| o == g).collect();
                    out.segments.push(Segment {
                        name: format!("responsibility of {}", glider.id),
                        mask: mask.clone(),
                    });
                    out.allowed[g] = Some(mask);
                }
            }
        }
        // Keep targets in order along the first glider's track.
        if let Some(g) = mission.fleet.first() {
            let frame = g.deployment.to_lonlat("deployment").map(LocalFrame::new).ok();
            if let (Some(frame), Ok(rec)) = (frame, g.recovery.to_lonlat("recovery")) {
                let (rx, ry) = frame.to_local(rec);
                let along = |p: &GeoPoint| {
                    p.to_lonlat("t")
                        .map(|q| {
                            let (x, y) = frame.to_local(q);
                            x * rx + y * ry
                        })
                        .unwrap_or(0.0)
                };
                out.targets
                    .sort_by(|a, b| along(&a.1).total_cmp(&along(&b.1)).then(a.0.cmp(&b.0)));
            }
        }
        Ok(out)
    }

    /// The search mask for glider number `index`, if restricted.
    pub fn allowed(&self, index: usize) -> Option<&[bool]> {
        self.allowed.get(index).and_then(|m| m.as_deref())
    }

    /// Index of the segment cell containing a position, by nearest grid node.
    pub fn cell_of(&self, p: LonLat) -> Option<usize> {
        self.geometry
            .nearest_node(p)
            .map(|(i, j)| j * self.geometry.lon.len + i)
    }
}

mod reachable;

/// Whether open water (not land or no-go) is at a point; shared by the reachability search.
fn open_water(masks: &OperationalMasks, p: LonLat, depth: f64) -> bool {
    matches!(
        masks.classify_depth(p, depth.is_finite().then_some(depth)),
        PointClass::Ocean | PointClass::Shallow
    )
}

/// Mean current at a point over the mission (start, middle, end) at the surface and 50 m.
fn mean_current(currents: &CurrentModel, p: LonLat, horizon_s: f64) -> [f64; 2] {
    let mut acc = [0.0, 0.0];
    let mut n = 0.0;
    for t in [0.0, 0.5 * horizon_s, horizon_s] {
        for z in [0.0, 50.0] {
            if let Ok([u, v]) = currents.velocity(p, z, t) {
                acc = [acc[0] + u, acc[1] + v];
                n += 1.0;
            }
        }
    }
    if n > 0.0 { [acc[0] / n, acc[1] / n] } else { acc }
}
