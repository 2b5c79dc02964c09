//! The shared tail of the curvilinear importers (ROMS, NEMO): reading a 2-D coordinate
//! pair as a [`CurvilinearGrid`], choosing the target grid, regridding level by level
//! from the bounding window of the located cells only, rotating grid-relative velocity
//! to east/north, and assembling the [`GriddedCurrent`].

use glider_core::foundation::grid::{Axes4, GridGeometry, PointsAxis, RegularAxis};
use glider_core::world::currents::GriddedCurrent;

use super::SourceRecord;
use super::curvilinear::{CurvilinearGrid, Location};
use super::request::ImportRequest;
use crate::cf::ConventionError;
use crate::netcdf::{Decode, NetCdf};

/// A curvilinear grid read from a 2-D lon/lat pair.
pub(crate) fn read_grid(nc: &NetCdf, lon: &str, lat: &str) -> Result<CurvilinearGrid, ConventionError> {
    let info = nc.variable_info(lon)?;
    let shape = info.shape();
    let unsupported = |reason: String| ConventionError::Unsupported {
        file: nc.name().to_owned(),
        construct: format!("coordinates `{lon}`/`{lat}`"),
        reason,
    };
    if shape.len() != 2 || nc.variable_info(lat)?.shape() != shape {
        return Err(unsupported(format!(
            "need two 2-D arrays of the same shape, found {shape:?}"
        )));
    }
    let (ny, nx) = (shape[0] as usize, shape[1] as usize);
    // ROMS packs coordinates into shorts with valid ranges in unpacked units; unpack only.
    let x = nc.read(lon, None, Decode::Unpack)?;
    let y = nc.read(lat, None, Decode::Unpack)?;
    // NEMO writes (0, 0) for the nodes of land processors it eliminated; such nodes, and
    // anything off the globe, are holes in the grid, not positions.
    let bad = |v: f64, lim: f64| !v.is_finite() || v.abs() > lim;
    let (x, y): (Vec<f64>, Vec<f64>) = x
        .into_iter()
        .zip(y)
        .map(|(a, b)| {
            if bad(a, 720.0) || bad(b, 90.0) || (a == 0.0 && b == 0.0) {
                (f64::NAN, f64::NAN)
            } else {
                (a, b)
            }
        })
        .unzip();
    CurvilinearGrid::new(x, y, ny, nx).map_err(unsupported)
}

/// Refuses an output of `cells` values over the file's cell limit, before allocating it:
/// a corrupt coordinate can make the target grid or the level count absurd.
pub(crate) fn check_cells(nc: &NetCdf, what: &str, cells: u128) -> Result<(), ConventionError> {
    let limit = nc.limits().max_cells;
    if cells > u128::from(limit) {
        return Err(crate::NetCdfError::TooLarge {
            file: nc.name().to_owned(),
            variable: what.to_owned(),
            cells,
            limit,
        }
        .into());
    }
    Ok(())
}

/// The target grid: the request's, or a regular grid over the box (or the file's
/// extent) at the file's own spacing; refused if it has more nodes than the cell limit.
pub(crate) fn target_geometry(
    req: &ImportRequest,
    grid: &CurvilinearGrid,
    nc: &NetCdf,
) -> Result<GridGeometry, ConventionError> {
    let nodes = |g: &GridGeometry| g.lon.len as u128 * g.lat.len as u128;
    if let Some(g) = req.target {
        check_cells(nc, "target grid", nodes(&g))?;
        return Ok(g);
    }
    let [w, s, e, n] = match req.bbox {
        Some(b) => [b.west_deg, b.south_deg, b.east_deg, b.north_deg],
        None => grid.bounds(),
    };
    let step = grid.typical_step_deg();
    let err = |e: glider_core::foundation::grid::GridError| ConventionError::Unsupported {
        file: nc.name().to_owned(),
        construct: "target grid".into(),
        reason: e.to_string(),
    };
    if step.is_nan() || step <= 0.0 {
        return Err(err(glider_core::foundation::grid::GridError::BadAxis {
            axis: "lon",
            reason: "the file's grid spacing could not be measured".into(),
        }));
    }
    let len = |lo: f64, hi: f64| ((hi - lo) / step).floor().max(0.0) + 1.0;
    check_cells(nc, "target grid", (len(w, e) * len(s, n)).min(u128::MAX as f64) as u128)?;
    let geometry = GridGeometry {
        lon: RegularAxis::new("lon", w, step, (len(w, e) as usize).max(2)).map_err(err)?,
        lat: RegularAxis::new("lat", s, step, (len(s, n) as usize).max(2)).map_err(err)?,
    };
    check_cells(nc, "target grid", nodes(&geometry))?;
    Ok(geometry)
}

/// Located target nodes and the file index window (rows, cols) their cells need.
pub(crate) struct Placement {
    pub locs: Vec<Option<Location>>,
    pub rows: std::ops::Range<u64>,
    pub cols: std::ops::Range<u64>,
}

pub(crate) fn place(
    grid: &CurvilinearGrid,
    target: &GridGeometry,
    nc: &NetCdf,
    what: &str,
) -> Result<Placement, ConventionError> {
    let locs = grid
        .locate_grid(target)
        .map_err(|reason| ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: format!("{what} grid"),
            reason,
        })?;
    let (mut r0, mut r1, mut c0, mut c1) = (usize::MAX, 0, usize::MAX, 0);
    for l in locs.iter().flatten() {
        let (j, i) = l.cell();
        (r0, r1, c0, c1) = (r0.min(j), r1.max(j + 2), c0.min(i), c1.max(i + 2));
    }
    if r0 == usize::MAX {
        return Err(ConventionError::OutsideWindow {
            file: nc.name().to_owned(),
            window: format!("{target:?}"),
            extent: format!("{what} grid {:?}", grid.bounds()),
        });
    }
    Ok(Placement {
        locs,
        rows: r0 as u64..r1 as u64,
        cols: c0 as u64..c1 as u64,
    })
}

impl Placement {
    /// Samples one level (a window `rows × cols` of the source, row-major) at every node.
    pub(crate) fn sample(&self, grid: &CurvilinearGrid, window: &[f32]) -> Vec<f32> {
        let (r0, c0, w) = (
            self.rows.start as usize,
            self.cols.start as usize,
            (self.cols.end - self.cols.start) as usize,
        );
        self.locs
            .iter()
            .map(|l| l.map_or(f32::NAN, |l| grid.sample_window(window, l, r0, c0, w)))
            .collect()
    }
}

/// Angle (radians, counter-clockwise from east) of the grid's i direction at every node
/// of a row-major window `width` nodes wide, from its longitudes and latitudes: forward
/// differences along i, backward at the last column, in a local metric frame.
pub(crate) fn grid_angle(lon: &[f32], lat: &[f32], width: usize) -> Vec<f32> {
    (0..lon.len())
        .map(|k| {
            let (k0, k1) = if (k + 1) % width == 0 { (k - 1, k) } else { (k, k + 1) };
            let dx = f64::from(lon[k1] - lon[k0]) * libm::cos(f64::from(lat[k]).to_radians());
            #[allow(clippy::cast_possible_truncation)]
            let a = libm::atan2(f64::from(lat[k1] - lat[k0]), dx) as f32;
            a
        })
        .collect()
}

/// Rotates grid-relative (along-i, along-j) velocity by the grid angle (radians,
/// counter-clockwise from east to the i axis) into east/north, in place.
pub(crate) fn rotate(u: &mut [f32], v: &mut [f32], cos_a: &[f32], sin_a: &[f32], plane: usize) {
    for (k, (a, b)) in u.iter_mut().zip(v.iter_mut()).enumerate() {
        let (c, s) = (cos_a[k % plane], sin_a[k % plane]);
        let (x, y) = (*a, *b);
        *a = x * c - y * s;
        *b = x * s + y * c;
    }
}

/// Builds the current, zeroing masked values if the request says so.
pub(crate) fn finish(
    nc: &NetCdf,
    req: &ImportRequest,
    geometry: GridGeometry,
    (time_s, depth_m): (Vec<f64>, Vec<f64>),
    mut u: Vec<f32>,
    mut v: Vec<f32>,
    mut rec: SourceRecord,
) -> Result<GriddedCurrent, ConventionError> {
    let masked = u.iter().chain(&v).filter(|x| x.is_nan()).count();
    if masked == u.len() + v.len() {
        return Err(ConventionError::AllFill {
            file: nc.name().to_owned(),
            variable: rec.variables.join(", "),
        });
    }
    if req.missing_as_zero && masked > 0 {
        u.iter_mut()
            .chain(v.iter_mut())
            .filter(|x| x.is_nan())
            .for_each(|x| *x = 0.0);
        rec.conversion(format!(
            "{masked} values masked, on land, below the seabed or outside the source grid, set to 0 m/s"
        ));
    }
    let err = |e: glider_core::foundation::grid::GridError| ConventionError::Unsupported {
        file: nc.name().to_owned(),
        construct: "current grid".into(),
        reason: e.to_string(),
    };
    let axes = Axes4 {
        time_s: PointsAxis::new("time", time_s).map_err(err)?,
        depth_m: PointsAxis::new("depth", depth_m).map_err(err)?,
        geometry,
    };
    GriddedCurrent::new(axes, u, v, req.policy, rec.provenance()).map_err(err)
}

/// Standard z levels (m) down to `deepest_m` (at most the 11 km of the deepest trench, so
/// a corrupt `h` cannot ask for millions of levels), as model output archives commonly use.
pub(crate) fn standard_depths(deepest_m: f64) -> Vec<f64> {
    let deepest_m = deepest_m.min(11_000.0);
    const LEVELS: [f64; 24] = [
        0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 50.0, 75.0, 100.0, 125.0, 150.0, 200.0, 250.0, 300.0, 400.0, 500.0,
        600.0, 700.0, 800.0, 900.0, 1000.0, 1250.0, 1500.0,
    ];
    let mut out: Vec<f64> = LEVELS.iter().copied().take_while(|&d| d < deepest_m).collect();
    let mut d = 2000.0;
    while d < deepest_m && out.last().is_some_and(|&l| l >= 1500.0) {
        out.push(d);
        d += 500.0;
    }
    if out.len() < 2 {
        out = vec![0.0, deepest_m.max(1.0)];
    } else if let Some(&last) = out.last()
        && last < deepest_m
    {
        out.push(deepest_m);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::standard_depths;

    #[test]
    fn standard_depths_follow_the_archive_levels_and_stop_at_the_seabed() {
        assert_eq!(standard_depths(12.0), vec![0.0, 5.0, 10.0, 12.0]);
        let deep = standard_depths(3_100.0);
        assert_eq!(&deep[deep.len() - 4..], &[2000.0, 2500.0, 3000.0, 3100.0]);
    }

    /// Regression: a corrupt `h` of 1e30 m once asked for ~2e27 levels.
    #[test]
    fn an_absurd_seabed_depth_gives_a_bounded_level_list() {
        let levels = standard_depths(1e30);
        assert!(levels.len() < 60, "{}", levels.len());
        assert_eq!(levels.last(), Some(&11_000.0));
        assert!(standard_depths(f64::NAN).len() < 60);
    }
}
