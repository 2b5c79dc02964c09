//! Reading values: whole variables or windows, in bounded blocks that follow the chunk
//! layout, through CF decoding, into f64 or f32 or a streaming sink.

use std::ops::Range;

use netcdf_reader::NcType;

use super::decode::{self, CfDecode, Decode};
use super::{NetCdf, NetCdfError, is_numeric, type_name};

impl NetCdf {
    /// Reads a window of a variable, decoded as `decode` says, into f64 (C order).
    /// `window` is one `start..end` per dimension; `None` reads it all.
    pub fn read(&self, variable: &str, window: Option<&[Range<u64>]>, decode: Decode) -> Result<Vec<f64>, NetCdfError> {
        let mut out = Vec::new();
        self.stream(variable, window, decode, &mut |block| out.extend_from_slice(block))?;
        Ok(out)
    }

    /// Like [`NetCdf::read`], narrowed to f32 as the core stores fields; the values are
    /// converted block by block, so the peak is the output plus one block.
    pub fn read_f32(
        &self,
        variable: &str,
        window: Option<&[Range<u64>]>,
        decode: Decode,
    ) -> Result<Vec<f32>, NetCdfError> {
        let cells = self.window_cells(variable, window)?;
        if let Some(out) = self.read_f32_direct(variable, window, decode)? {
            return Ok(out);
        }
        let mut out = Vec::with_capacity(usize::try_from(cells).unwrap_or(0));
        #[allow(clippy::cast_possible_truncation)]
        self.stream(variable, window, decode, &mut |block| {
            out.extend(block.iter().map(|&v| v as f32))
        })?;
        Ok(out)
    }

    /// Number of values a window holds, after checking it against the variable.
    pub fn window_cells(&self, variable: &str, window: Option<&[Range<u64>]>) -> Result<u64, NetCdfError> {
        let (_, v) = self.raw_variable(variable)?;
        let shape: Vec<u64> = v.dimensions.iter().map(|d| d.size).collect();
        let ranges = self.resolve_window(variable, &shape, window)?;
        let cells: u128 = ranges.iter().map(|r| u128::from(r.end - r.start)).product();
        if cells > u128::from(self.limits.max_cells) {
            return Err(NetCdfError::TooLarge {
                file: self.name.clone(),
                variable: variable.to_owned(),
                cells,
                limit: self.limits.max_cells,
            });
        }
        Ok(cells as u64)
    }

    fn resolve_window(
        &self,
        variable: &str,
        shape: &[u64],
        window: Option<&[Range<u64>]>,
    ) -> Result<Vec<Range<u64>>, NetCdfError> {
        let Some(w) = window else {
            return Ok(shape.iter().map(|&n| 0..n).collect());
        };
        let bad = |reason: String| NetCdfError::BadWindow {
            file: self.name.clone(),
            variable: variable.to_owned(),
            reason,
        };
        if w.len() != shape.len() {
            return Err(bad(format!("{} ranges given for {} dimensions", w.len(), shape.len())));
        }
        for (i, (r, &n)) in w.iter().zip(shape).enumerate() {
            if r.start >= r.end || r.end > n {
                return Err(bad(format!(
                    "range {}..{} on dimension {i} of length {n}",
                    r.start, r.end
                )));
            }
        }
        Ok(w.to_vec())
    }

    /// `read_f32` for float variables whose decoding only masks: blocks are read as f32
    /// and masked in place, and a window of one block is returned without a copy, so the
    /// peak stays near the output's own size. `None` where the general path applies.
    fn read_f32_direct(
        &self,
        variable: &str,
        window: Option<&[Range<u64>]>,
        decode: Decode,
    ) -> Result<Option<Vec<f32>>, NetCdfError> {
        let (stored, v) = self.raw_variable(variable)?;
        let cf = CfDecode::new(v, decode);
        if v.dtype != NcType::Float || !cf.masks_only() || v.dimensions.is_empty() {
            return Ok(None);
        }
        let shape: Vec<u64> = v.dimensions.iter().map(|d| d.size).collect();
        let ranges = self.resolve_window(variable, &shape, window)?;
        if ranges.iter().any(|r| r.is_empty()) {
            return Ok(None);
        }
        let blocks = decode::blocks(&ranges, self.chunk_shape(&stored).as_deref());
        let read = |selection| -> Result<Vec<f32>, NetCdfError> {
            let data = self
                .file
                .read_variable_slice::<f32>(&stored, selection)
                .map_err(|e| self.read_err(variable, e))?;
            let mut block = match data.into_raw_vec_and_offset() {
                (vec, Some(0) | None) => vec,
                (vec, Some(offset)) => vec[offset..].to_vec(),
            };
            cf.apply_f32(&mut block);
            Ok(block)
        };
        if let [only] = blocks.as_slice() {
            return read(only).map(Some);
        }
        let cells = self.window_cells(variable, window)?;
        let mut out = Vec::with_capacity(usize::try_from(cells).unwrap_or(0));
        for selection in &blocks {
            out.extend_from_slice(&read(selection)?);
        }
        Ok(Some(out))
    }

    /// Streams a window block by block (C order), so statistics over a large variable
    /// never hold it whole.
    pub fn stream(
        &self,
        variable: &str,
        window: Option<&[Range<u64>]>,
        decode: Decode,
        sink: &mut dyn FnMut(&[f64]),
    ) -> Result<(), NetCdfError> {
        let (stored, v) = self.raw_variable(variable)?;
        if !is_numeric(&v.dtype) {
            return Err(NetCdfError::NotNumeric {
                file: self.name.clone(),
                variable: variable.to_owned(),
                dtype: type_name(&v.dtype),
            });
        }
        let cells = self.window_cells(variable, window)?;
        let shape: Vec<u64> = v.dimensions.iter().map(|d| d.size).collect();
        let ranges = self.resolve_window(variable, &shape, window)?;
        let cf = CfDecode::new(v, decode);
        if ranges.is_empty() || cells == 0 {
            if cells == 1 {
                let mut data = self
                    .file
                    .read_variable_as_f64(&stored)
                    .map_err(|e| self.read_err(variable, e))?;
                let block = data.as_slice_mut().unwrap_or(&mut []);
                cf.apply(block);
                sink(block);
            }
            return Ok(());
        }
        let blocks = decode::blocks(&ranges, self.chunk_shape(&stored).as_deref());
        if v.dtype == NcType::Float {
            // Read as stored and widen here: cheaper than the crate's per-element f64 map.
            let mut wide = Vec::new();
            for selection in &blocks {
                let data = self
                    .file
                    .read_variable_slice::<f32>(&stored, selection)
                    .map_err(|e| self.read_err(variable, e))?;
                wide.clear();
                match data.as_slice() {
                    Some(flat) => wide.extend(flat.iter().map(|&x| f64::from(x))),
                    None => wide.extend(data.iter().map(|&x| f64::from(x))),
                }
                cf.apply(&mut wide);
                sink(&wide);
            }
            return Ok(());
        }
        for selection in &blocks {
            let mut data = self
                .file
                .read_variable_slice_as_f64(&stored, selection)
                .map_err(|e| self.read_err(variable, e))?;
            let mut owned;
            let block = if let Some(s) = data.as_slice_mut() {
                s
            } else {
                owned = data.iter().copied().collect::<Vec<f64>>();
                owned.as_mut_slice()
            };
            cf.apply(block);
            sink(block);
        }
        Ok(())
    }
}
