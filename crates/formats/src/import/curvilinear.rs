//! Regridding from a curvilinear lon/lat grid (ROMS `lon_rho`/`lat_rho`, NEMO
//! `nav_lon`/`nav_lat`) to a regular mission grid: each target node is located in the
//! source quadrilateral that contains it (a bucket index finds candidates; the inverse
//! bilinear map is solved by Newton's method in a local metric frame), then sampled
//! bilinearly in the cell's own (s, t) coordinates. A node outside every cell, or with a
//! missing corner, is missing.
//!
//! Written here because no pure-Rust crate regrids curvilinear ocean grids; xESMF and
//! ESMF are Python/Fortran. The method is the one Parcels and OpenDrift use for the
//! same grids (search, then inverse bilinear).

use glider_core::foundation::grid::GridGeometry;

/// Most bucket entries per grid cell before a grid is refused as overlapping.
pub const INDEX_BUDGET: u64 = 16;

/// Most candidate cells tested per target node, on average, before regridding is refused,
/// in units of the index's mean bucket size (at least this many cells): a sound grid
/// tests about half a bucket per node; a fuzzed one that piles its cells into a few
/// buckets tests thousands.
pub const SEARCH_BUDGET: u64 = 16;

/// A curvilinear grid of `ny × nx` nodes, row-major (j slow, i fast).
#[derive(Debug, Clone)]
pub struct CurvilinearGrid {
    lon: Vec<f64>,
    lat: Vec<f64>,
    ny: usize,
    nx: usize,
    buckets: Vec<Vec<u32>>,
    bucket_n: usize,
    /// Mean entries per bucket, rounded up: the unit of the search budget.
    mean_bucket: u64,
    bounds: [f64; 4],
}

/// Where a target node falls: cell (j, i) and its bilinear weights' coordinates. Kept to
/// 16 bytes (f32 weights are ample for f32 output) because the importers hold one per
/// target node for each of the rho, u and v grids.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Location {
    j: u32,
    i: u32,
    s: f32,
    t: f32,
}

impl Location {
    /// The cell's lower-left node (j, i).
    pub fn cell(&self) -> (usize, usize) {
        (self.j as usize, self.i as usize)
    }

    fn parts(self) -> (usize, usize, f64, f64) {
        (self.j as usize, self.i as usize, f64::from(self.s), f64::from(self.t))
    }
}

impl CurvilinearGrid {
    /// Indexes a grid; non-finite coordinates (land in some files) leave their cells out.
    /// Refused, with the reason, if it has fewer than 2×2 valid nodes or if its cells
    /// overlap so much (a corrupt coordinate stretching cells across the domain) that the
    /// index would pass [`INDEX_BUDGET`] entries per cell.
    pub fn new(lon: Vec<f64>, lat: Vec<f64>, ny: usize, nx: usize) -> Result<Self, String> {
        if ny < 2 || nx < 2 || lon.len() != ny * nx || lat.len() != ny * nx {
            return Err(format!("a {ny} x {nx} grid has fewer than 2 x 2 nodes"));
        }
        let finite = |k: usize| lon[k].is_finite() && lat[k].is_finite();
        let (mut w, mut e, mut s, mut n) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for k in (0..lon.len()).filter(|&k| finite(k)) {
            (w, e, s, n) = (w.min(lon[k]), e.max(lon[k]), s.min(lat[k]), n.max(lat[k]));
        }
        if w >= e || s >= n {
            return Err("fewer than 2 x 2 valid nodes".into());
        }
        let bucket_n = ((ny * nx) as f64).sqrt().ceil().clamp(1.0, 512.0) as usize;
        let mut g = Self {
            lon,
            lat,
            ny,
            nx,
            buckets: vec![Vec::new(); bucket_n * bucket_n],
            bucket_n,
            mean_bucket: 1,
            bounds: [w, s, e, n],
        };
        let budget = INDEX_BUDGET * (ny * nx) as u64 + (1 << 20);
        let mut entries = 0u64;
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let corners = g.corners(j, i);
                if corners.iter().any(|&(x, y)| !(x.is_finite() && y.is_finite())) {
                    continue;
                }
                let (bx0, by0) = g.bucket(
                    corners.iter().map(|c| c.0).fold(f64::INFINITY, f64::min),
                    corners.iter().map(|c| c.1).fold(f64::INFINITY, f64::min),
                );
                let (bx1, by1) = g.bucket(
                    corners.iter().map(|c| c.0).fold(f64::NEG_INFINITY, f64::max),
                    corners.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max),
                );
                entries += ((by1 - by0 + 1) * (bx1 - bx0 + 1)) as u64;
                if entries > budget {
                    return Err(format!(
                        "its cells overlap (cell ({j}, {i}) spans lon {:.3}..{:.3}): the coordinates look corrupt",
                        corners.iter().map(|c| c.0).fold(f64::INFINITY, f64::min),
                        corners.iter().map(|c| c.0).fold(f64::NEG_INFINITY, f64::max)
                    ));
                }
                for by in by0..=by1 {
                    for bx in bx0..=bx1 {
                        g.buckets[by * bucket_n + bx].push((j * nx + i) as u32);
                    }
                }
            }
        }
        g.mean_bucket = entries.div_ceil((bucket_n * bucket_n) as u64).max(1);
        Ok(g)
    }

    /// Extent (west, south, east, north) of the finite nodes.
    pub fn bounds(&self) -> [f64; 4] {
        self.bounds
    }

    /// Median spacing between neighbouring nodes along j (degrees of latitude).
    pub fn typical_step_deg(&self) -> f64 {
        let mut d: Vec<f64> = (0..self.ny - 1)
            .step_by((self.ny / 16).max(1))
            .flat_map(|j| (0..self.nx).step_by((self.nx / 16).max(1)).map(move |i| (j, i)))
            .map(|(j, i)| {
                let (a, b) = (j * self.nx + i, (j + 1) * self.nx + i);
                let dx = (self.lon[b] - self.lon[a]) * libm::cos(self.lat[a].to_radians());
                let dy = self.lat[b] - self.lat[a];
                (dx * dx + dy * dy).sqrt()
            })
            .filter(|x| x.is_finite() && *x > 0.0)
            .collect();
        d.sort_by(f64::total_cmp);
        d.get(d.len() / 2).copied().unwrap_or(0.0)
    }

    fn bucket(&self, x: f64, y: f64) -> (usize, usize) {
        let [w, s, e, n] = self.bounds;
        let f = |v: f64, lo: f64, hi: f64| {
            (((v - lo) / (hi - lo) * self.bucket_n as f64).floor().max(0.0) as usize).min(self.bucket_n - 1)
        };
        (f(x, w, e), f(y, s, n))
    }

    fn corners(&self, j: usize, i: usize) -> [(f64, f64); 4] {
        let k = |jj: usize, ii: usize| (self.lon[jj * self.nx + ii], self.lat[jj * self.nx + ii]);
        [k(j, i), k(j, i + 1), k(j + 1, i), k(j + 1, i + 1)]
    }

    /// The cell containing (lon, lat), if any.
    pub fn locate(&self, lon: f64, lat: f64) -> Option<Location> {
        self.locate_counting(lon, lat, &mut 0)
    }

    /// [`CurvilinearGrid::locate`], adding the cells it tested to `tests`.
    fn locate_counting(&self, lon: f64, lat: f64, tests: &mut u64) -> Option<Location> {
        let [w, s, e, n] = self.bounds;
        if !(lon >= w && lon <= e && lat >= s && lat <= n) {
            return None;
        }
        let (bx, by) = self.bucket(lon, lat);
        let kx = libm::cos(lat.to_radians());
        let candidates = &self.buckets[by * self.bucket_n + bx];
        *tests += candidates.len() as u64;
        for &c in candidates {
            let (j, i) = (c as usize / self.nx, c as usize % self.nx);
            let p = self.corners(j, i).map(|(x, y)| ((x - lon) * kx, y - lat));
            if let Some((s, t)) = inverse_bilinear(p) {
                #[allow(clippy::cast_possible_truncation)]
                return Some(Location {
                    j: u32::try_from(j).ok()?,
                    i: u32::try_from(i).ok()?,
                    s: s as f32,
                    t: t as f32,
                });
            }
        }
        None
    }

    /// Bilinear value of a node field at a location; missing if a corner is.
    pub fn sample(&self, field: &[f32], at: Location) -> f32 {
        bilinear(at, |jj, ii| f64::from(field[jj * self.nx + ii]))
    }

    /// Like [`CurvilinearGrid::sample`] on a field read for the window whose first row and
    /// column are `r0`, `c0` and whose width is `width`.
    pub fn sample_window(&self, window: &[f32], at: Location, r0: usize, c0: usize, width: usize) -> f32 {
        bilinear(at, |jj, ii| f64::from(window[(jj - r0) * width + (ii - c0)]))
    }

    /// Locations of every node of a regular grid (row-major, south to north). Refused if
    /// the search would test more than [`SEARCH_BUDGET`] cells per node on average (cells
    /// piled into a few buckets by corrupt coordinates), so a bad file cannot stall a tab.
    pub fn locate_grid(&self, geometry: &GridGeometry) -> Result<Vec<Option<Location>>, String> {
        let nodes = geometry.lat.len * geometry.lon.len;
        let budget = SEARCH_BUDGET * self.mean_bucket * nodes as u64 + (1 << 20);
        let mut tests = 0u64;
        let mut out = Vec::with_capacity(nodes);
        for j in 0..geometry.lat.len {
            let y = geometry.lat.value(j);
            for i in 0..geometry.lon.len {
                out.push(self.locate_counting(geometry.lon.value(i), y, &mut tests));
            }
            if tests > budget {
                return Err(format!(
                    "locating {nodes} target nodes needed over {budget} cell tests: the grid's cells pile up, the coordinates look corrupt"
                ));
            }
        }
        Ok(out)
    }
}

/// The bilinear blend of node values `k(j, i)` at a location's cell and weights.
fn bilinear(at: Location, k: impl Fn(usize, usize) -> f64) -> f32 {
    let (j, i, s, t) = at.parts();
    let v = (1.0 - t) * ((1.0 - s) * k(j, i) + s * k(j, i + 1)) + t * ((1.0 - s) * k(j + 1, i) + s * k(j + 1, i + 1));
    #[allow(clippy::cast_possible_truncation)]
    let out = v as f32;
    out
}

/// (s, t) in [0, 1]² with p00·(1-s)(1-t) + p01·s(1-t) + p10·(1-s)t + p11·st = 0, the
/// corners given relative to the query point.
fn inverse_bilinear(p: [(f64, f64); 4]) -> Option<(f64, f64)> {
    let [p00, p01, p10, p11] = p;
    let (mut s, mut t) = (0.5, 0.5);
    for _ in 0..12 {
        let f = |a: f64, b: f64, c: f64, d: f64| {
            (1.0 - s) * (1.0 - t) * a + s * (1.0 - t) * b + (1.0 - s) * t * c + s * t * d
        };
        let (fx, fy) = (f(p00.0, p01.0, p10.0, p11.0), f(p00.1, p01.1, p10.1, p11.1));
        let dxs = (1.0 - t) * (p01.0 - p00.0) + t * (p11.0 - p10.0);
        let dys = (1.0 - t) * (p01.1 - p00.1) + t * (p11.1 - p10.1);
        let dxt = (1.0 - s) * (p10.0 - p00.0) + s * (p11.0 - p01.0);
        let dyt = (1.0 - s) * (p10.1 - p00.1) + s * (p11.1 - p01.1);
        let det = dxs * dyt - dxt * dys;
        if det.abs() < 1e-300 {
            return None;
        }
        let ds = (fx * dyt - fy * dxt) / det;
        let dt = (fy * dxs - fx * dys) / det;
        s -= ds;
        t -= dt;
        if ds.abs() < 1e-12 && dt.abs() < 1e-12 {
            break;
        }
    }
    const EPS: f64 = 1e-9;
    ((-EPS..=1.0 + EPS).contains(&s) && (-EPS..=1.0 + EPS).contains(&t)).then(|| (s.clamp(0.0, 1.0), t.clamp(0.0, 1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glider_core::foundation::grid::RegularAxis;

    /// A rotated, sheared grid on which a linear field is reproduced exactly.
    #[test]
    fn a_linear_field_is_reproduced_on_a_rotated_grid() {
        let (ny, nx) = (30, 40);
        let (mut lon, mut lat) = (Vec::new(), Vec::new());
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (i as f64 * 0.05, j as f64 * 0.04);
                lon.push(10.0 + x * 0.9 - y * 0.3);
                lat.push(50.0 + x * 0.3 + y * 0.95);
            }
        }
        let field: Vec<f32> = lon.iter().zip(&lat).map(|(x, y)| (2.0 * x - 3.0 * y) as f32).collect();
        let g = CurvilinearGrid::new(lon, lat, ny, nx).unwrap();
        let geometry = GridGeometry {
            lon: RegularAxis::new("lon", 10.2, 0.02, 60).unwrap(),
            lat: RegularAxis::new("lat", 50.3, 0.02, 40).unwrap(),
        };
        let mut found = 0;
        for (k, loc) in g.locate_grid(&geometry).unwrap().into_iter().enumerate() {
            let Some(loc) = loc else { continue };
            let (x, y) = (geometry.lon.value(k % 60), geometry.lat.value(k / 60));
            let expected = 2.0 * x - 3.0 * y;
            assert!((f64::from(g.sample(&field, loc)) - expected).abs() < 2e-4, "({x},{y})");
            found += 1;
        }
        assert!(found > 1500, "{found}");
        assert!(g.locate(0.0, 0.0).is_none());
    }

    /// Regression (fuzz finding): one corrupt node stretched the index over a wide box and
    /// piled every other cell into a few buckets, so regridding tested millions of cells.
    #[test]
    fn cells_piled_up_by_a_corrupt_node_are_refused_not_searched() {
        let n = 200;
        let (mut lon, mut lat) = (Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..n {
                lon.push(i as f64 * 1e-4);
                lat.push(j as f64 * 1e-4);
            }
        }
        (lon[0], lat[0]) = (100.0, 80.0);
        let g = CurvilinearGrid::new(lon, lat, n, n).unwrap();
        let geometry = GridGeometry {
            lon: RegularAxis::new("lon", 0.001, 1e-4, 100).unwrap(),
            lat: RegularAxis::new("lat", 0.001, 1e-4, 100).unwrap(),
        };
        let err = g.locate_grid(&geometry).unwrap_err();
        assert!(err.contains("pile up"), "{err}");
    }
}
