//! Regular longitude/latitude grids and 4D (time, depth, lat, lon) grids with linear
//! interpolation along every axis and a declared policy outside the support.
//!
//! Grids keep their georeference in degrees, as their source files do; sampling takes
//! the core's radian positions. Values are stored as `f32` (the precision of the files
//! they come from) and interpolated in `f64`. Layout is row-major with longitude
//! fastest: index = ((t·nz + z)·nlat + lat)·nlon + lon.

mod axis;
mod field;
mod interpolate;

use serde::{Deserialize, Serialize};

pub(crate) use axis::Bracket;
pub use axis::{PointsAxis, RegularAxis};
pub use field::{Axes4, Field4, Grid2, GridGeometry, SupportPolicy};
pub use interpolate::Slice;

/// Serde for `f32` value arrays: each value as the shortest decimal that reads back to
/// the same `f32` (so packs stay small and exact), NaN (missing data) as `null`.
pub mod f32_values {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes values as numbers or `null`.
    pub fn serialize<S: Serializer>(values: &[f32], s: S) -> Result<S::Ok, S::Error> {
        let short: Vec<Option<f64>> = values.iter().map(|v| v.is_finite().then(|| shortest(*v))).collect();
        short.serialize(s)
    }

    /// The `f64` of `v`'s shortest decimal as Rust writes it (`Display`), which the pack
    /// format is defined by. `zmij` (what `serde_json` formats floats with, several times
    /// faster) finds the same shortest, closest digits except where `v` lies exactly halfway
    /// between two of them: Rust then rounds up, `zmij` to even (473.453125 is 473.45313 in
    /// Rust, 473.45312 in `zmij`). Such a `v` has at most ten significant decimal digits, so
    /// only those values take `Display`. The two paths give the same `f64` for every one of
    /// the 4,278,190,080 finite `f32` values (the ignored test `every_f32_…`, 20 minutes of
    /// two cores); the unit test checks the halfway cases and a stride through all exponents.
    fn shortest(v: f32) -> f64 {
        if halfway_possible(v) {
            return by_display(v);
        }
        zmij::Buffer::new()
            .format_finite(v)
            .parse::<f64>()
            .unwrap_or_else(|_| by_display(v))
    }

    /// Whether `v`'s exact decimal value has at most ten significant digits (so it could be
    /// the midpoint of two nine-digit decimals); true, to be safe, from 2^41 up (odd m·2^e
    /// with e > 40).
    fn halfway_possible(v: f32) -> bool {
        let bits = v.to_bits();
        let biased = (bits >> 23) & 0xff;
        let fraction = bits & 0x7f_ffff;
        let (mut m, mut e) = if biased == 0 {
            (fraction, -149)
        } else {
            (fraction | 0x80_0000, biased as i32 - 150)
        };
        if m == 0 {
            return false;
        }
        let zeros = m.trailing_zeros();
        m >>= zeros;
        e += zeros as i32;
        // v = m * 2^e with m odd: its significant digits are those of m * 2^e less its
        // trailing zeros (e >= 0), or those of m * 5^-e (e < 0: v = m * 5^-e / 10^-e). In
        // 64 bits (wasm has no 128-bit product): m < 2^24, so m * 2^e fits for e <= 40, and
        // m * 5^k >= 5^k passes ten digits beyond k = 14 while m * 5^14 < 2^57.
        let digits_of = if e >= 0 {
            if e > 40 {
                return true;
            }
            let mut n = u64::from(m) << e;
            while n % 10 == 0 {
                n /= 10;
            }
            n
        } else {
            let k = e.unsigned_abs();
            if k > 14 {
                return false;
            }
            u64::from(m) * 5u64.pow(k)
        };
        digits_of < 10_000_000_000
    }

    fn by_display(v: f32) -> f64 {
        use core::fmt::Write;
        let mut buf = Stack { bytes: [0; 64], len: 0 };
        match write!(buf, "{v}") {
            Ok(()) => core::str::from_utf8(&buf.bytes[..buf.len])
                .ok()
                .and_then(|t| t.parse::<f64>().ok())
                .unwrap_or(f64::from(v)),
            Err(_) => f64::from(v),
        }
    }

    /// A fixed buffer for one formatted `f32` (at most 48 bytes: `-1e-45` is written out
    /// in full as 47 digits and a sign).
    struct Stack {
        bytes: [u8; 64],
        len: usize,
    }

    impl core::fmt::Write for Stack {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            let end = self.len + s.len();
            let slot = self.bytes.get_mut(self.len..end).ok_or(core::fmt::Error)?;
            slot.copy_from_slice(s.as_bytes());
            self.len = end;
            Ok(())
        }
    }

    /// Reads numbers or `null` (NaN).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f32>, D::Error> {
        let raw: Vec<Option<f32>> = Vec::deserialize(d)?;
        Ok(raw.into_iter().map(|v| v.unwrap_or(f32::NAN)).collect())
    }

    #[cfg(test)]
    mod tests {
        use super::*;
        #[cfg(target_arch = "wasm32")]
        use wasm_bindgen_test::wasm_bindgen_test as test;

        #[test]
        fn the_fast_path_gives_what_display_gives() {
            // Halfway values (Display rounds them up, zmij to even), the extremes, and a
            // stride through every exponent; the ignored test below takes all 2^32.
            for v in [
                473.453_13_f32,
                1_511.031_3,
                -4_192_311.3,
                1e-45,
                -1e-45,
                f32::MAX,
                f32::MIN_POSITIVE,
                0.1,
                216_000.0,
                0.0,
                -0.0,
            ] {
                assert_eq!(shortest(v).to_bits(), by_display(v).to_bits(), "{v}");
            }
            assert!(halfway_possible(f32::from_bits(0x43ec_ba00)) && !halfway_possible(0.1));
            let mut bits = 0u32;
            while let Some(next) = bits.checked_add(65_521) {
                let v = f32::from_bits(bits);
                if v.is_finite() {
                    assert_eq!(shortest(v).to_bits(), by_display(v).to_bits(), "{bits:#x}");
                }
                bits = next;
            }
        }

        #[test]
        fn the_halfway_check_at_its_bounds_counts_digits_exactly() {
            // The value m·2^e's significant digits, counted exactly in 128 bits (m odd).
            let digits = |m: u32, e: i32| -> u128 {
                if e >= 0 {
                    let mut n = u128::from(m) << e;
                    while n.is_multiple_of(10) {
                        n /= 10;
                    }
                    n
                } else {
                    u128::from(m) * 5u128.pow(e.unsigned_abs())
                }
            };
            let of = |m: u32, e: i32| (m as f32) * 2f32.powi(e);
            // Near the ten-digit limit where 5^k takes it (k = 14, 15), where 2^e's trailing
            // zeros do (5^10 · 2^40 = 10^10 · 2^30), and the largest significand.
            for (m, e) in [
                (1, -14),
                (3, -14),
                (1, -15),
                (9_765_625, 40),
                (9_765_625, 39),
                (1, 40),
                ((1 << 24) - 1, 40),
                ((1 << 24) - 1, -14),
            ] {
                let v = of(m, e);
                assert_eq!(halfway_possible(v), digits(m, e) < 10_000_000_000, "{m}·2^{e}");
            }
            assert!(halfway_possible(of(1, -14)) && !halfway_possible(of(3, -14)) && !halfway_possible(of(1, -15)));
            assert!(halfway_possible(of(9_765_625, 40)) && !halfway_possible(of(1, 40)));
            assert!(halfway_possible(of(1, 41)), "e > 40 is taken as possible");
        }

        #[cfg(not(target_arch = "wasm32"))]
        #[test]
        #[ignore = "every f32 bit pattern, minutes in release: cargo test --release -p glider_core --lib -- --ignored every_f32"]
        fn every_f32_takes_the_same_value_on_the_fast_path() {
            let differ = std::thread::scope(|scope| {
                let halves = [0u32, 1 << 31].map(|lo| {
                    scope.spawn(move || {
                        (lo..=lo + (u32::MAX >> 1))
                            .map(f32::from_bits)
                            .filter(|v| v.is_finite() && shortest(*v).to_bits() != by_display(*v).to_bits())
                            .count()
                    })
                });
                halves.into_iter().map(|h| h.join().unwrap()).sum::<usize>()
            });
            assert_eq!(differ, 0);
        }
    }
}

/// Largest number of cells a grid may hold (256 Mi). Larger requests are refused
/// instead of exhausting the memory of a browser tab.
pub const MAX_GRID_CELLS: usize = 1 << 28;

/// Errors in grid geometry or contents.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// An axis has no points, a non-finite or zero step, or non-increasing values.
    #[error("axis `{axis}` is invalid: {reason}")]
    BadAxis {
        /// Axis name.
        axis: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The value array does not match the axes.
    #[error("grid `{name}` has {got} values but its axes need {expected}")]
    ShapeMismatch {
        /// Grid name.
        name: String,
        /// Values required by the axes.
        expected: usize,
        /// Values supplied.
        got: usize,
    },
    /// More cells than [`MAX_GRID_CELLS`].
    #[error("grid `{name}` would hold {cells} cells, more than the limit of {limit}")]
    TooLarge {
        /// Grid name.
        name: String,
        /// Cells requested.
        cells: u128,
        /// The limit.
        limit: usize,
    },
}

/// What a sampler does outside an axis's support.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Support {
    /// Use the nearest edge value.
    #[default]
    Clamp,
    /// The field is zero outside the support.
    Zero,
    /// Sampling outside the support is an error.
    Error,
}

/// Names of the four axes, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisName {
    /// Time since the mission epoch.
    Time,
    /// Depth below the surface.
    Depth,
    /// Latitude.
    Lat,
    /// Longitude.
    Lon,
}

impl core::fmt::Display for AxisName {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Time => "time",
            Self::Depth => "depth",
            Self::Lat => "latitude",
            Self::Lon => "longitude",
        })
    }
}

/// A sample requested outside a grid's support under [`Support::Error`], or where the
/// grid holds no data (NaN).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SampleError {
    /// Outside an axis's support.
    #[error("{axis} {value} is outside the field support [{min}, {max}]")]
    OutOfSupport {
        /// Which axis.
        axis: AxisName,
        /// The requested coordinate (degrees, metres or seconds).
        value: f64,
        /// Support start.
        min: f64,
        /// Support end.
        max: f64,
    },
    /// The grid holds NaN at a contributing node.
    #[error("the field has no data at this point")]
    Missing,
}

/// Checks that a product of dimensions stays under [`MAX_GRID_CELLS`].
pub fn check_cells(name: &str, dims: &[usize]) -> Result<usize, GridError> {
    let cells: u128 = dims.iter().map(|&d| d as u128).product();
    if cells > MAX_GRID_CELLS as u128 {
        return Err(GridError::TooLarge {
            name: name.to_owned(),
            cells,
            limit: MAX_GRID_CELLS,
        });
    }
    Ok(cells as usize)
}
