//! Terrain level of detail: a height pyramid (the packed height texture's mip levels) and a
//! chunked quadtree of tiles chosen per frame by screen-space error under a triangle budget.
//!
//! Every tile is the same 64 × 64-cell mesh with a skirt, drawn instanced; the vertex shader
//! reads its heights from the pyramid level of the tile, so no per-tile buffers exist and
//! the whole pyramid stays resident (that is the tile cache: nothing to evict or rebuild
//! when the camera moves). The pyramid decimates (level L holds node i·2^L of level 0), so
//! a coarse tile's vertices lie exactly on fine nodes and skirts hide the remaining cracks.
//! Written here rather than taken from a crate because no maintained Rust crate does
//! GPU-instanced chunked LOD over a plain height array.

use glam::Vec3;

/// Cells per tile side.
pub const TILE_CELLS: usize = 64;
/// Triangles in one tile: the 64 × 64 cells and the four skirts.
pub const TILE_TRIANGLES: usize = TILE_CELLS * TILE_CELLS * 2 + 4 * TILE_CELLS * 2;
/// Most triangles one frame draws: the budget keeps it under the 1 million target.
pub const TRIANGLE_BUDGET: usize = 950_000;

/// The height pyramid and per-tile height bounds.
#[derive(Clone, Debug)]
pub struct Pyramid {
    /// Nodes along x and y at level 0.
    pub nx: usize,
    /// Nodes along y at level 0.
    pub ny: usize,
    /// Heights (z up = −depth, metres) per level; NaN nodes replaced by a neighbour's value.
    pub levels: Vec<Level>,
    /// Coarsest level: one tile covers the grid.
    pub root_level: u32,
    /// (min, max) height of each tile, per level, row-major over that level's tiles.
    bounds: Vec<Vec<[f32; 2]>>,
}

/// One decimated level of the height pyramid.
#[derive(Clone, Debug)]
pub struct Level {
    /// Texels along x.
    pub width: usize,
    /// Texels along y.
    pub height: usize,
    /// Heights, row-major.
    pub z_m: Vec<f32>,
}

/// One tile to draw: level and tile index at that level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileKey {
    /// Pyramid level (0 is full resolution).
    pub level: u32,
    /// Tile column at that level.
    pub tx: u32,
    /// Tile row at that level.
    pub ty: u32,
}

/// What the frame looks from, for tile selection.
#[derive(Clone, Copy, Debug)]
pub struct LodView {
    /// Camera position, world metres (z already exaggerated).
    pub eye: Vec3,
    /// Frustum planes (a, b, c, d) with inside a·x + b·y + c·z + d ≥ 0.
    pub planes: [[f32; 4]; 6],
    /// Pixels per radian at the screen centre: viewport height / (2 tan(fov/2)).
    pub px_per_rad: f32,
    /// Refine until a tile's cell projects below this many pixels.
    pub max_error_px: f32,
}

/// Tile grid placement: world metres of node (0, 0) and the node spacing.
#[derive(Clone, Copy, Debug)]
pub struct Placement {
    /// World x of node (0, 0).
    pub x0_m: f32,
    /// World y of node (0, 0).
    pub y0_m: f32,
    /// Node spacing along x, metres.
    pub dx_m: f32,
    /// Node spacing along y, metres.
    pub dy_m: f32,
    /// Vertical exaggeration.
    pub exaggeration: f32,
}

impl Pyramid {
    /// Builds the pyramid from level-0 heights (z up, metres), `nx × ny`, NaN allowed.
    ///
    /// ```
    /// let z: Vec<f32> = (0..129 * 129).map(|i| -(i % 129) as f32).collect();
    /// let p = glider_view::lod::Pyramid::build(129, 129, &z);
    /// assert_eq!(p.root_level, 1);
    /// assert_eq!(p.levels[1].width, 65);
    /// ```
    pub fn build(nx: usize, ny: usize, z_m: &[f32]) -> Self {
        let mut base = z_m.to_vec();
        fill_missing(&mut base, nx, ny);
        let cells = (nx.max(ny) - 1).max(1);
        let mut root_level = 0u32;
        while (TILE_CELLS << root_level) < cells {
            root_level += 1;
        }
        let mut levels = vec![Level {
            width: nx,
            height: ny,
            z_m: base,
        }];
        for l in 1..=root_level as usize {
            let prev = &levels[l - 1];
            let width = (prev.width - 1).div_ceil(2) + 1;
            let height = (prev.height - 1).div_ceil(2) + 1;
            let mut z = Vec::with_capacity(width * height);
            for j in 0..height {
                let pj = (j * 2).min(prev.height - 1);
                let row = &prev.z_m[pj * prev.width..(pj + 1) * prev.width];
                z.extend((0..width).map(|i| row[(i * 2).min(prev.width - 1)]));
            }
            levels.push(Level { width, height, z_m: z });
        }
        let bounds = tile_bounds(&levels[0], root_level);
        Pyramid {
            nx,
            ny,
            levels,
            root_level,
            bounds,
        }
    }

    /// Tiles along x and y at `level`.
    pub fn tiles_at(&self, level: u32) -> (u32, u32) {
        let span = TILE_CELLS << level;
        (
            ((self.nx - 1).max(1)).div_ceil(span) as u32,
            ((self.ny - 1).max(1)).div_ceil(span) as u32,
        )
    }

    /// Height bounds of a tile (over the full-resolution nodes it covers).
    pub fn bounds(&self, key: TileKey) -> [f32; 2] {
        let (tw, _) = self.tiles_at(key.level);
        self.bounds[key.level as usize][(key.ty * tw + key.tx) as usize]
    }

    /// The tiles to draw this frame, coarse to fine by error, under [`TRIANGLE_BUDGET`].
    pub fn select(&self, view: &LodView, at: &Placement) -> Vec<TileKey> {
        let root = TileKey {
            level: self.root_level,
            tx: 0,
            ty: 0,
        };
        let (rw, rh) = self.tiles_at(self.root_level);
        let mut open: Vec<(f32, TileKey)> = Vec::new();
        let mut done = Vec::new();
        for ty in 0..rh {
            for tx in 0..rw {
                let key = TileKey { tx, ty, ..root };
                if self.visible(key, view, at) {
                    open.push((self.error_px(key, view, at), key));
                }
            }
        }
        // Split the worst tile while its error is too large and the budget allows.
        while let Some(worst) = open
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.0.total_cmp(&b.1.0))
            .map(|(i, _)| i)
        {
            let (err, key) = open[worst];
            let drawn = (open.len() + done.len() + 3) * TILE_TRIANGLES;
            if key.level == 0 || err <= view.max_error_px || drawn > TRIANGLE_BUDGET {
                open.swap_remove(worst);
                done.push(key);
                continue;
            }
            open.swap_remove(worst);
            let (cw, ch) = self.tiles_at(key.level - 1);
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let child = TileKey {
                    level: key.level - 1,
                    tx: key.tx * 2 + dx,
                    ty: key.ty * 2 + dy,
                };
                if child.tx < cw && child.ty < ch && self.visible(child, view, at) {
                    open.push((self.error_px(child, view, at), child));
                }
            }
        }
        done.sort_by_key(|k| (k.level, k.ty, k.tx));
        done
    }

    fn aabb(&self, key: TileKey, at: &Placement) -> (Vec3, Vec3) {
        let span = (TILE_CELLS << key.level) as f32;
        let [zmin, zmax] = self.bounds(key);
        let x0 = at.x0_m + key.tx as f32 * span * at.dx_m;
        let y0 = at.y0_m + key.ty as f32 * span * at.dy_m;
        let x1 = (x0 + span * at.dx_m).min(at.x0_m + (self.nx - 1) as f32 * at.dx_m);
        let y1 = (y0 + span * at.dy_m).min(at.y0_m + (self.ny - 1) as f32 * at.dy_m);
        let skirt = span * at.dx_m.max(at.dy_m) * 0.02;
        (
            Vec3::new(x0, y0, zmin * at.exaggeration - skirt),
            Vec3::new(x1, y1, zmax * at.exaggeration),
        )
    }

    fn visible(&self, key: TileKey, view: &LodView, at: &Placement) -> bool {
        let (lo, hi) = self.aabb(key, at);
        view.planes.iter().all(|p| {
            let v = Vec3::new(
                if p[0] >= 0.0 { hi.x } else { lo.x },
                if p[1] >= 0.0 { hi.y } else { lo.y },
                if p[2] >= 0.0 { hi.z } else { lo.z },
            );
            p[0] * v.x + p[1] * v.y + p[2] * v.z + p[3] >= 0.0
        })
    }

    /// Projected size in pixels of one cell of this tile seen from the eye.
    fn error_px(&self, key: TileKey, view: &LodView, at: &Placement) -> f32 {
        let (lo, hi) = self.aabb(key, at);
        let nearest = view.eye.clamp(lo, hi);
        let distance = (view.eye - nearest).length().max(1e-3);
        let cell = ((1u32 << key.level) as f32) * at.dx_m.max(at.dy_m);
        cell / distance * view.px_per_rad
    }
}

/// Replaces NaN nodes by the nearest finite node along the row, then the column, so the
/// mesh stays closed; the shader still colours them as unknown through the depth texture.
fn fill_missing(z: &mut [f32], nx: usize, ny: usize) {
    let fallback = z.iter().copied().find(|v| v.is_finite()).unwrap_or(0.0);
    for j in 0..ny {
        let row = &mut z[j * nx..(j + 1) * nx];
        let mut last = row.iter().copied().find(|v| v.is_finite());
        for v in row.iter_mut() {
            if v.is_finite() {
                last = Some(*v);
            } else if let Some(l) = last {
                *v = l;
            }
        }
    }
    for v in z.iter_mut() {
        if !v.is_finite() {
            *v = fallback;
        }
    }
}

/// Min/max over each tile's level-0 nodes, for every level (children merged upward).
fn tile_bounds(base: &Level, root_level: u32) -> Vec<Vec<[f32; 2]>> {
    let tiles = |n: usize| (n - 1).max(1).div_ceil(TILE_CELLS);
    let (tw, th) = (tiles(base.width), tiles(base.height));
    let mut level0 = vec![[f32::INFINITY, f32::NEG_INFINITY]; tw * th];
    for j in 0..base.height {
        // A node on a tile edge belongs to both tiles.
        let tys = [j / TILE_CELLS, j.saturating_sub(1) / TILE_CELLS];
        for i in 0..base.width {
            let z = base.z_m[j * base.width + i];
            for ty in tys {
                for tx in [i / TILE_CELLS, i.saturating_sub(1) / TILE_CELLS] {
                    if tx < tw && ty < th {
                        let b = &mut level0[ty * tw + tx];
                        b[0] = b[0].min(z);
                        b[1] = b[1].max(z);
                    }
                }
            }
        }
    }
    let mut out = vec![level0];
    let (mut w, mut h) = (tw, th);
    for _ in 0..root_level {
        let (pw, ph) = (w.div_ceil(2), h.div_ceil(2));
        let prev = out.last().map(Vec::as_slice).unwrap_or_default();
        let mut next = vec![[f32::INFINITY, f32::NEG_INFINITY]; pw * ph];
        for ty in 0..h {
            for tx in 0..w {
                let (c, p) = (prev[ty * w + tx], &mut next[(ty / 2) * pw + tx / 2]);
                p[0] = p[0].min(c[0]);
                p[1] = p[1].max(c[1]);
            }
        }
        out.push(next);
        (w, h) = (pw, ph);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn everything_visible(eye: Vec3, max_error_px: f32) -> LodView {
        LodView {
            eye,
            planes: [[0.0, 0.0, 0.0, 1.0]; 6],
            px_per_rad: 800.0,
            max_error_px,
        }
    }

    const AT: Placement = Placement {
        x0_m: 0.0,
        y0_m: 0.0,
        dx_m: 100.0,
        dy_m: 100.0,
        exaggeration: 1.0,
    };

    #[test]
    fn pyramid_levels_decimate_and_bounds_cover_every_node() {
        let n = 257;
        let z: Vec<f32> = (0..n * n)
            .map(|k| ((k % n) as f32 * 0.1).sin() * 50.0 - (k / n) as f32)
            .collect();
        let p = Pyramid::build(n, n, &z);
        assert_eq!(p.root_level, 2);
        assert_eq!((p.levels[1].width, p.levels[2].width), (129, 65));
        assert_eq!(
            p.levels[2].z_m[3 * 65 + 5],
            z[12 * n + 20],
            "level 2 node (5,3) is level-0 node (20,12)"
        );
        for level in 0..=p.root_level {
            let (tw, th) = p.tiles_at(level);
            let span = TILE_CELLS << level;
            for ty in 0..th {
                for tx in 0..tw {
                    let [lo, hi] = p.bounds(TileKey { level, tx, ty });
                    for j in (ty as usize * span)..=((ty as usize + 1) * span).min(n - 1) {
                        for i in (tx as usize * span)..=((tx as usize + 1) * span).min(n - 1) {
                            assert!(z[j * n + i] >= lo && z[j * n + i] <= hi);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn near_tiles_are_finer_than_far_tiles() {
        let n = 1025;
        let p = Pyramid::build(n, n, &vec![-100.0; n * n]);
        let tiles = p.select(&everything_visible(Vec3::new(0.0, 0.0, 2_000.0), 2.0), &AT);
        let near = tiles.iter().find(|t| t.tx == 0 && t.ty == 0).unwrap();
        let far = tiles.iter().max_by_key(|t| t.tx << t.level).unwrap();
        assert!(near.level < far.level, "{near:?} vs {far:?}");
        // The chosen tiles cover the grid exactly once.
        let covered: usize = tiles.iter().map(|t| (TILE_CELLS << t.level).pow(2)).sum();
        assert_eq!(covered, (n - 1) * (n - 1));
    }

    #[test]
    fn the_triangle_budget_holds_at_any_zoom() {
        let n = 4097;
        let p = Pyramid::build(n, n, &vec![-100.0; n * n]);
        for height in [10.0, 1_000.0, 100_000.0, 1e7] {
            let tiles = p.select(&everything_visible(Vec3::new(200_000.0, 200_000.0, height), 0.5), &AT);
            assert!(
                tiles.len() * TILE_TRIANGLES <= TRIANGLE_BUDGET,
                "{} tiles at {height} m",
                tiles.len()
            );
            assert!(!tiles.is_empty());
        }
    }

    #[test]
    fn tiles_outside_the_frustum_are_culled() {
        let n = 513;
        let p = Pyramid::build(n, n, &vec![-100.0; n * n]);
        // Only x ≤ 10 km is inside: the first two tile columns at level 0 (6.4 km each).
        let mut view = everything_visible(Vec3::new(0.0, 0.0, 500.0), 1.0);
        view.planes[0] = [-1.0, 0.0, 0.0, 10_000.0];
        let tiles = p.select(&view, &AT);
        assert!(
            tiles
                .iter()
                .all(|t| (t.tx as usize * (TILE_CELLS << t.level)) as f32 * 100.0 <= 10_000.0)
        );
    }

    #[test]
    fn missing_nodes_are_filled_so_the_mesh_stays_closed() {
        let mut z = vec![f32::NAN, -5.0, f32::NAN, f32::NAN];
        fill_missing(&mut z, 2, 2);
        assert_eq!(z, [-5.0, -5.0, -5.0, -5.0]);
    }
}
