//! CF decoding of raw values (`_Unsigned`, masking, `scale_factor`/`add_offset`) and the
//! split of a window into bounded blocks.
//!
//! The masking rules are netCDF4-python's (`Variable._toma`, 1.7), the reference the
//! conformance tests compare against, because the CF text leaves choices open:
//! * `missing_value` (scalar or list) and `_FillValue` mask equal values (NaN matches NaN);
//! * without `_FillValue`, the type's default fill masks (byte types too: netCDF4-python
//!   skips them only for variables written in no-fill mode, which a reader cannot see);
//! * `valid_range`, else `valid_min`/`valid_max`, mask values outside them;
//! * each attribute is used only if it converts to the variable's type exactly, so a
//!   float `valid_min` on packed shorts is compared in packed units or not at all;
//! * all comparisons are on the packed values; unpacking (`v·scale_factor + add_offset`)
//!   comes last and is skipped when it is the identity.

use netcdf_reader::{NcSliceInfo, NcSliceInfoElem, NcType, NcVariable};

/// Values per block when a window is streamed (8 MiB of f64).
pub(crate) const BLOCK_CELLS: u64 = 1 << 20;

/// Largest block when growing one to whole chunks along the split dimension: a chunked
/// variable is then decompressed once per chunk without a cache large enough to hold a
/// band of chunks (32 MiB of f64).
pub(crate) const ALIGNED_BLOCK_CELLS: u64 = 4 << 20;

/// How raw values become numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Decode {
    /// Mask fill, missing and out-of-range values to NaN, then unpack (CF; the default).
    #[default]
    Cf,
    /// Unpack only. ROMS stretching curves carry `valid_min`/`valid_max` in unpacked
    /// units on packed shorts, which CF masking would misread.
    Unpack,
    /// The stored numbers as they are.
    Raw,
}

/// Integer types' bit widths and signedness, for `_Unsigned` and safe casts.
fn int_bits(t: &NcType) -> Option<(u32, bool)> {
    Some(match t {
        NcType::Byte => (8, true),
        NcType::UByte => (8, false),
        NcType::Short => (16, true),
        NcType::UShort => (16, false),
        NcType::Int => (32, true),
        NcType::UInt => (32, false),
        NcType::Int64 => (64, true),
        NcType::UInt64 => (64, false),
        _ => return None,
    })
}

/// netCDF-C's default fill value for a type.
fn default_fill(t: &NcType) -> Option<f64> {
    Some(match t {
        NcType::Byte => -127.0,
        NcType::UByte => 255.0,
        NcType::Short => -32767.0,
        NcType::UShort => 65535.0,
        NcType::Int => -2_147_483_647.0,
        NcType::UInt => 4_294_967_295.0,
        NcType::Int64 => -9_223_372_036_854_775_806.0,
        NcType::UInt64 => 18_446_744_073_709_551_614.0,
        NcType::Float => f64::from(9.969_21e36_f32),
        NcType::Double => 9.969_209_968_386_869e36,
        _ => return None,
    })
}

/// `value` converted to the variable's type, if that loses nothing (netCDF4-python's
/// `_safecast`: the cast compares equal to the original).
fn safe_cast(value: f64, t: &NcType) -> Option<f64> {
    if let Some((bits, signed)) = int_bits(t) {
        let (lo, hi) = if signed {
            (-(2f64.powi(bits as i32 - 1)), 2f64.powi(bits as i32 - 1) - 1.0)
        } else {
            (0.0, 2f64.powi(bits as i32) - 1.0)
        };
        return (value.fract() == 0.0 && value >= lo && value <= hi).then_some(value);
    }
    match t {
        #[allow(clippy::cast_possible_truncation)]
        NcType::Float => {
            let c = f64::from(value as f32);
            (c == value || value.is_nan()).then_some(c)
        }
        NcType::Double => Some(value),
        _ => None,
    }
}

/// The decoding one variable needs, worked out once from its attributes.
#[derive(Debug, Clone)]
pub struct CfDecode {
    /// Bits to add 2^bits to negative values when `_Unsigned = "true"`.
    unsigned_bits: Option<u32>,
    equal_masks: Vec<f64>,
    mask_nan: bool,
    valid_min: Option<f64>,
    valid_max: Option<f64>,
    scale: Option<f64>,
    offset: Option<f64>,
}

impl CfDecode {
    /// Reads the attributes that decoding `v` under `decode` needs.
    pub fn new(v: &NcVariable, decode: Decode) -> Self {
        let attr = |name: &str| v.attribute(name).and_then(|a| a.value.as_f64_vec());
        let unsigned = v
            .attribute("_Unsigned")
            .and_then(|a| a.value.as_string())
            .is_some_and(|s| s == "true" || s == "True");
        let unsigned_bits = int_bits(&v.dtype)
            .filter(|&(_, signed)| signed && unsigned)
            .map(|b| b.0);
        let reinterpret = |x: f64| match unsigned_bits {
            Some(bits) if x < 0.0 => x + 2f64.powi(bits as i32),
            _ => x,
        };
        let safe_all = |name: &str| -> Option<Vec<f64>> {
            let vals = attr(name)?;
            vals.iter().map(|&x| safe_cast(x, &v.dtype).map(reinterpret)).collect()
        };
        let mut d = Self {
            unsigned_bits,
            equal_masks: Vec::new(),
            mask_nan: false,
            valid_min: None,
            valid_max: None,
            scale: None,
            offset: None,
        };
        if decode == Decode::Cf {
            let mut push = |x: f64| {
                if x.is_nan() {
                    d.mask_nan = true;
                } else {
                    d.equal_masks.push(x);
                }
            };
            safe_all("missing_value").into_iter().flatten().for_each(&mut push);
            match safe_all("_FillValue") {
                Some(fill) => fill.into_iter().take(1).for_each(&mut push),
                None if v.attribute("_FillValue").is_none() => {
                    if let Some(f) = default_fill(&v.dtype) {
                        push(reinterpret(f));
                    }
                }
                None => {}
            }
            match safe_all("valid_range").filter(|r| r.len() == 2) {
                Some(r) => (d.valid_min, d.valid_max) = (Some(r[0]), Some(r[1])),
                None => {
                    d.valid_min = safe_all("valid_min").and_then(|x| x.first().copied());
                    d.valid_max = safe_all("valid_max").and_then(|x| x.first().copied());
                }
            }
        }
        if decode != Decode::Raw {
            d.scale = attr("scale_factor")
                .and_then(|x| x.first().copied())
                .filter(|s| s.is_finite());
            d.offset = attr("add_offset")
                .and_then(|x| x.first().copied())
                .filter(|s| s.is_finite());
        }
        d
    }

    /// Whether values pass through unchanged.
    pub fn is_identity(&self) -> bool {
        self.unsigned_bits.is_none()
            && self.equal_masks.is_empty()
            && !self.mask_nan
            && self.valid_min.is_none()
            && self.valid_max.is_none()
            && self.scale.is_none_or(|s| s == 1.0)
            && self.offset.is_none_or(|o| o == 0.0)
    }

    /// Whether decoding only masks (no `_Unsigned`, no unpacking), so it can run on f32
    /// values without changing any that survive.
    pub fn masks_only(&self) -> bool {
        self.unsigned_bits.is_none() && self.scale.is_none_or(|s| s == 1.0) && self.offset.is_none_or(|o| o == 0.0)
    }

    /// Masks a block of f32 values in place, with the same rules as [`CfDecode::apply`]
    /// (f32 to f64 is exact); only for decodings that [`CfDecode::masks_only`].
    pub fn apply_f32(&self, block: &mut [f32]) {
        debug_assert!(self.masks_only());
        if self.is_identity() {
            return;
        }
        for x in block {
            let v = f64::from(*x);
            if (self.mask_nan && v.is_nan())
                || self.equal_masks.contains(&v)
                || self.valid_min.is_some_and(|m| v < m)
                || self.valid_max.is_some_and(|m| v > m)
            {
                *x = f32::NAN;
            }
        }
    }

    /// Decodes a block in place; masked values become NaN.
    pub fn apply(&self, block: &mut [f64]) {
        if self.is_identity() {
            return;
        }
        // The common case, a float variable masked by one fill value, as a loop the
        // compiler vectorises (masking NaN to NaN changes nothing, so `mask_nan` is moot).
        if let [fill] = self.equal_masks[..]
            && self.masks_only()
            && self.valid_min.is_none()
            && self.valid_max.is_none()
        {
            for x in block {
                *x = if *x == fill { f64::NAN } else { *x };
            }
            return;
        }
        // As netCDF4-python: multiply only by a scale that is not 1, add only an offset that
        // is not 0, so unpacked-free values (and the sign of a zero) pass unchanged.
        let scale = self.scale.filter(|&s| s != 1.0);
        let offset = self.offset.filter(|&o| o != 0.0);
        for x in block {
            let mut v = *x;
            if let Some(bits) = self.unsigned_bits
                && v < 0.0
            {
                v += 2f64.powi(bits as i32);
            }
            let masked = (self.mask_nan && v.is_nan())
                || self.equal_masks.contains(&v)
                || self.valid_min.is_some_and(|m| v < m)
                || self.valid_max.is_some_and(|m| v > m);
            if masked {
                *x = f64::NAN;
                continue;
            }
            if let Some(s) = scale {
                v *= s;
            }
            if let Some(o) = offset {
                v += o;
            }
            *x = v;
        }
    }
}

/// Splits a window into hyperslabs of at most [`BLOCK_CELLS`] values whose
/// concatenation is the window in C order: the outer dimensions are walked one index at
/// a time until the rest fits, and that dimension is cut into runs. With the variable's
/// `chunks`, runs start and end on chunk boundaries (growing to at most
/// [`ALIGNED_BLOCK_CELLS`]) so that no chunk is decompressed for two blocks.
pub(crate) fn blocks(ranges: &[std::ops::Range<u64>], chunks: Option<&[u64]>) -> Vec<NcSliceInfo> {
    let n = ranges.len();
    let lens: Vec<u64> = ranges.iter().map(|r| r.end - r.start).collect();
    // The outermost dimension d whose inner product (dims after d) fits a block.
    let mut d = n - 1;
    let mut inner = 1u64;
    while d > 0 && inner.saturating_mul(lens[d]) <= BLOCK_CELLS {
        inner *= lens[d];
        d -= 1;
    }
    let mut run = (BLOCK_CELLS / inner.max(1)).max(1);
    let chunk = chunks.and_then(|c| c.get(d).copied()).filter(|&c| c > 1);
    let chunk = chunk.filter(|&c| c.saturating_mul(inner) <= ALIGNED_BLOCK_CELLS && run < lens[d]);
    if let Some(c) = chunk {
        run = run.div_ceil(c) * c;
    }
    // Next run end: `run` on, pulled back to a chunk boundary when aligning.
    let next_end = |start: u64| match chunk {
        Some(c) => ((start + run) / c * c).max(start + 1),
        None => start + run,
    };
    let mut out = Vec::new();
    let mut idx: Vec<u64> = ranges[..d].iter().map(|r| r.start).collect();
    loop {
        let mut start = ranges[d].start;
        while start < ranges[d].end {
            let end = next_end(start).min(ranges[d].end);
            let mut sel: Vec<NcSliceInfoElem> = idx
                .iter()
                .map(|&i| NcSliceInfoElem::Slice {
                    start: i,
                    end: i + 1,
                    step: 1,
                })
                .collect();
            sel.push(NcSliceInfoElem::Slice { start, end, step: 1 });
            sel.extend(ranges[d + 1..].iter().map(|r| NcSliceInfoElem::Slice {
                start: r.start,
                end: r.end,
                step: 1,
            }));
            out.push(NcSliceInfo { selections: sel });
            start = end;
        }
        // Odometer over the outer dimensions.
        let mut k = d;
        loop {
            if k == 0 {
                return out;
            }
            k -= 1;
            idx[k] += 1;
            if idx[k] < ranges[k].end {
                break;
            }
            idx[k] = ranges[k].start;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(s: &NcSliceInfo) -> u64 {
        s.selections
            .iter()
            .map(|e| match e {
                NcSliceInfoElem::Slice { start, end, .. } => end - start,
                NcSliceInfoElem::Index(_) => 1,
            })
            .product()
    }

    #[test]
    fn blocks_cover_a_large_window_in_c_order_within_the_block_limit() {
        let ranges = [2..5, 0..3, 10..1034, 0..1500];
        let b = blocks(&ranges, None);
        let total: u64 = b.iter().map(cells).sum();
        assert_eq!(total, 3 * 3 * 1024 * 1500);
        assert!(b.iter().all(|s| cells(s) <= BLOCK_CELLS));
        // The first block starts at the window's origin; the last ends at its far corner.
        let first = &b[0].selections;
        assert_eq!(
            first[0],
            NcSliceInfoElem::Slice {
                start: 2,
                end: 3,
                step: 1
            }
        );
        let last = &b.last().unwrap().selections;
        assert_eq!(
            last[0],
            NcSliceInfoElem::Slice {
                start: 4,
                end: 5,
                step: 1
            }
        );
        let NcSliceInfoElem::Slice { end, .. } = last[2] else {
            panic!()
        };
        assert_eq!(end, 1034);
    }

    #[test]
    fn a_small_window_is_one_block() {
        let b = blocks(&[0..157, 0..216], Some(&[64, 64]));
        assert_eq!(b.len(), 1);
        assert_eq!(cells(&b[0]), 157 * 216);
    }

    fn row_range(s: &NcSliceInfo) -> (u64, u64) {
        let NcSliceInfoElem::Slice { start, end, .. } = s.selections[0] else {
            panic!()
        };
        (start, end)
    }

    #[test]
    fn blocks_of_a_chunked_variable_break_only_on_chunk_boundaries() {
        // 16384 columns: 64 rows fit 1 Mi cells; chunks of 256 rows grow each run to 256.
        let b = blocks(&[100..2000, 0..16384], Some(&[256, 256]));
        let rows: Vec<(u64, u64)> = b.iter().map(row_range).collect();
        assert_eq!(rows[0], (100, 256), "the first run ends at the first chunk boundary");
        assert_eq!(rows[1], (256, 512));
        assert_eq!(rows.last(), Some(&(1792, 2000)));
        assert!(rows.windows(2).all(|w| w[0].1 == w[1].0), "runs tile the window");
        assert!(b.iter().all(|s| cells(s) <= ALIGNED_BLOCK_CELLS));
        // A chunk band too big to align falls back to plain runs.
        let wide = blocks(&[0..4096, 0..16384], Some(&[4096, 1]));
        assert!(wide.iter().all(|s| cells(s) <= BLOCK_CELLS));
    }

    #[test]
    fn safe_cast_refuses_lossy_attributes() {
        assert_eq!(safe_cast(-1.0, &NcType::Short), Some(-1.0));
        assert_eq!(safe_cast(-1.5, &NcType::Short), None);
        assert_eq!(safe_cast(40000.0, &NcType::Short), None);
        assert_eq!(safe_cast(0.1, &NcType::Float), None);
        assert_eq!(safe_cast(0.5, &NcType::Float), Some(0.5));
    }
}
