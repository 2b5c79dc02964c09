//! The horizontal window of a regular lon/lat variable: which file indices cover a
//! geographic box (one cell of margin so bilinear sampling works to the box edge), how a
//! longitude seam is crossed (0/360 files read west of Greenwich, global files read
//! across their wrap, windows east of 180° for antimeridian missions), and the assembly
//! of the pieces into south-to-north, west-to-east rows.

use std::ops::Range;

use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::grid::{GridGeometry, RegularAxis};

use crate::cf::{ConventionError, RegularCoords};
use crate::netcdf::{Decode, NetCdf};

/// File index ranges and the output geometry of a horizontal window.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizontalWindow {
    /// Latitude index range in file order.
    pub lat: Range<u64>,
    /// Longitude index ranges in file order, read one after another (two across a wrap).
    pub lon_pieces: Vec<Range<u64>>,
    /// The file stores latitude north to south.
    pub lat_descending: bool,
    /// The file stores longitude east to west.
    pub lon_descending: bool,
    /// Output geometry: increasing, continuous longitudes.
    pub geometry: GridGeometry,
    /// Degrees added to the file's longitudes (a multiple of 360).
    pub lon_shift_deg: f64,
}

/// Index range `[i0, i1)` of an increasing regular axis covering `lo..=hi`, one node of
/// margin each side, clipped to the axis.
fn covering(start: f64, step: f64, len: usize, lo: f64, hi: f64) -> Option<Range<usize>> {
    let i0 = ((lo - start) / step).floor() - 1.0;
    let i1 = ((hi - start) / step).ceil() + 1.0;
    let i0 = i0.max(0.0);
    let i1 = i1.min(len as f64 - 1.0);
    (i1 > i0).then(|| i0 as usize..i1 as usize + 1)
}

fn to_file(r: &Range<usize>, len: usize, descending: bool) -> Range<u64> {
    if descending {
        (len - r.end) as u64..(len - r.start) as u64
    } else {
        r.start as u64..r.end as u64
    }
}

/// Works out the window of `bbox` (or the whole grid, with 0..360 files moved west of
/// Greenwich when they lie wholly there) on coordinates `lon` and `lat`.
pub fn horizontal_window(
    nc: &NetCdf,
    lon: RegularCoords,
    lat: RegularCoords,
    bbox: Option<&BoundingBox>,
) -> Result<HorizontalWindow, ConventionError> {
    let outside = |b: &BoundingBox| ConventionError::OutsideWindow {
        file: nc.name().to_owned(),
        window: format!("{}..{} E, {}..{} N", b.west_deg, b.east_deg, b.south_deg, b.north_deg),
        extent: format!(
            "{}..{} E, {}..{} N",
            lon.start,
            lon.start + lon.step * (lon.len - 1) as f64,
            lat.start,
            lat.start + lat.step * (lat.len - 1) as f64
        ),
    };
    let global = lon.step * lon.len as f64 >= 360.0 - 1e-6 * lon.step;
    let lat_range = match bbox {
        Some(b) => covering(lat.start, lat.step, lat.len, b.south_deg, b.north_deg).ok_or_else(|| outside(b))?,
        None => 0..lat.len,
    };
    let lon_end = lon.start + lon.step * (lon.len - 1) as f64;
    let (lon_out_start, count, shift, pieces) = match bbox {
        None => {
            let shift = if lon.start >= 180.0 { -360.0 } else { 0.0 };
            (lon.start + shift, lon.len, shift, std::iter::once(0..lon.len).collect())
        }
        Some(b) if global => {
            // Output nodes on the file's lattice, from just west of the box to just east.
            let first = ((b.west_deg - lon.start) / lon.step).floor() as i64 - 1;
            let last = ((b.east_deg - lon.start) / lon.step).ceil() as i64 + 1;
            let count = usize::try_from(last - first + 1).unwrap_or(0).min(lon.len);
            let n = lon.len as i64;
            let i0 = first.rem_euclid(n) as usize;
            let out_start = lon.start + first as f64 * lon.step;
            let shift = out_start - (lon.start + i0 as f64 * lon.step);
            let pieces = if i0 + count <= lon.len {
                std::iter::once(i0..i0 + count).collect()
            } else {
                vec![i0..lon.len, 0..i0 + count - lon.len]
            };
            (out_start, count, shift, pieces)
        }
        Some(b) => {
            // Regional file: the shift by a multiple of 360 that overlaps the box most.
            let overlap = |k: f64| (b.east_deg.min(lon_end + k) - b.west_deg.max(lon.start + k)).max(0.0);
            let shift = [0.0, -360.0, 360.0]
                .into_iter()
                .fold(
                    (0.0, -1.0),
                    |best, k| if overlap(k) > best.1 { (k, overlap(k)) } else { best },
                )
                .0;
            let r = covering(lon.start + shift, lon.step, lon.len, b.west_deg, b.east_deg).ok_or_else(|| outside(b))?;
            (
                lon.start + shift + r.start as f64 * lon.step,
                r.len(),
                shift,
                std::iter::once(r).collect(),
            )
        }
    };
    let lat_axis = RegularAxis {
        start: lat.start + lat_range.start as f64 * lat.step,
        step: lat.step,
        len: lat_range.len(),
    };
    let lon_axis = RegularAxis {
        start: lon_out_start,
        step: lon.step,
        len: count,
    };
    // File order: a descending file stores the pieces' mirror images, in reverse.
    let lon_pieces = if lon.descending {
        pieces.iter().rev().map(|r| to_file(r, lon.len, true)).collect()
    } else {
        pieces.iter().map(|r| to_file(r, lon.len, false)).collect()
    };
    Ok(HorizontalWindow {
        lat: to_file(&lat_range, lat.len, lat.descending),
        lon_pieces,
        lat_descending: lat.descending,
        lon_descending: lon.descending,
        geometry: GridGeometry {
            lon: lon_axis,
            lat: lat_axis,
        },
        lon_shift_deg: shift,
    })
}

impl HorizontalWindow {
    /// Reads `variable` over `outer` (ranges for the dimensions before lat, lon) and this
    /// window, returning values in C order with latitude south to north and longitude
    /// west to east.
    pub fn read(
        &self,
        nc: &NetCdf,
        variable: &str,
        outer: &[Range<u64>],
        decode: Decode,
    ) -> Result<Vec<f32>, ConventionError> {
        let ny = (self.lat.end - self.lat.start) as usize;
        let nx = self.geometry.lon.len;
        let planes: usize = outer.iter().map(|r| (r.end - r.start) as usize).product();
        let mut out = vec![f32::NAN; planes * ny * nx];
        let mut col0 = 0usize;
        for piece in &self.lon_pieces {
            let w = (piece.end - piece.start) as usize;
            let mut window: Vec<Range<u64>> = outer.to_vec();
            window.push(self.lat.clone());
            window.push(piece.clone());
            let values = nc.read_f32(variable, Some(&window), decode)?;
            for p in 0..planes {
                for row in 0..ny {
                    let out_row = if self.lat_descending { ny - 1 - row } else { row };
                    let src = &values[(p * ny + row) * w..(p * ny + row + 1) * w];
                    let dst = &mut out[(p * ny + out_row) * nx..(p * ny + out_row + 1) * nx];
                    for (c, &v) in src.iter().enumerate() {
                        let x = if self.lon_descending {
                            nx - 1 - (col0 + c)
                        } else {
                            col0 + c
                        };
                        dst[x] = v;
                    }
                }
            }
            col0 += w;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covering_adds_one_node_of_margin_and_clips() {
        assert_eq!(covering(0.0, 1.0, 10, 2.5, 4.5), Some(1..7));
        assert_eq!(covering(0.0, 1.0, 10, -5.0, 3.0), Some(0..5));
        assert_eq!(covering(0.0, 1.0, 10, 20.0, 30.0), None);
    }

    #[test]
    fn descending_ranges_map_to_file_indices() {
        assert_eq!(to_file(&(0..3), 10, true), 7..10);
        assert_eq!(to_file(&(2..5), 10, false), 2..5);
    }
}
