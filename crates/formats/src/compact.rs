//! The compact relief: a [`Bathymetry`] in a few lines of header and two bytes a cell, the
//! form the CLI and the page carry the ETOPO5 Gulf grid in ([`crate::builtin`]).
//!
//! The page's science worker must start without the NetCDF reader (its wasm is held to a
//! megabyte), and the frozen packs are rebuilt there from this relief rather than shipped
//! (1.1 MB of JSON each), so the relief is the one input every built-in episode comes from.
//! No relief format in a library stores a `Provenance` and f32 depths exactly, so this one
//! is ours, and small:
//!
//! ```text
//! b"GLRELIEF"                 8 bytes, magic
//! version                     u32 LE, 1
//! header_bytes                u32 LE
//! header                      canonical JSON {"encoding", "geometry", "provenance"}
//! values                      lat.len × lon.len cells, row by row from the south-west:
//!   "negated-i16": i16 LE elevation e, depth = -(e as f32); i16::MIN is missing (NaN)
//!   "f32":         f32 LE depth
//! ```
//!
//! [`encode`] picks `negated-i16` only when every cell decodes to the same bits (ETOPO's
//! whole metres do, `-0.0` included), so decoding always gives back the grid that was
//! encoded, bit for bit: the packs cut from it, and their digests, do not change.
//!
//! ```
//! let relief = glider_formats::builtin::source_relief().unwrap();
//! let bytes = glider_formats::compact::encode(&relief).unwrap();
//! assert_eq!(glider_formats::compact::decode(&bytes).unwrap(), relief);
//! assert!(glider_formats::compact::decode(&bytes[..40]).is_err());
//! ```

use glider_core::foundation::canonical::to_canonical_json;
use glider_core::foundation::grid::{Grid2, GridGeometry};
use glider_core::foundation::provenance::Provenance;
use glider_core::world::bathymetry::Bathymetry;
use serde::{Deserialize, Serialize};

const MAGIC: &[u8; 8] = b"GLRELIEF";
const VERSION: u32 = 1;
/// Longest header read: a relief's provenance is a few hundred bytes.
const MAX_HEADER_BYTES: usize = 1 << 20;
const MISSING: i16 = i16::MIN;

/// Why compact relief bytes could not be read or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompactError {
    /// The bytes do not start with the magic.
    #[error("not a compact relief (no GLRELIEF magic)")]
    Magic,
    /// A version this reader does not know.
    #[error("compact relief version {0}; this reader reads version {VERSION}")]
    Version(u32),
    /// Fewer bytes than the header says.
    #[error("compact relief truncated: {needed} bytes needed, {have} present")]
    Truncated {
        /// Bytes the header and geometry call for.
        needed: usize,
        /// Bytes given.
        have: usize,
    },
    /// The header is not the JSON it should be.
    #[error("compact relief header: {0}")]
    Header(String),
    /// The grid it holds is not valid bathymetry.
    #[error("compact relief grid: {0}")]
    Grid(String),
}

#[derive(Serialize, Deserialize)]
struct Header {
    encoding: Encoding,
    geometry: GridGeometry,
    provenance: Provenance,
}

#[derive(Serialize, Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
enum Encoding {
    NegatedI16,
    F32,
}

/// The elevation cell that decodes to `depth` bit for bit, if there is one.
fn as_i16(depth: f32) -> Option<i16> {
    if depth.is_nan() {
        return Some(MISSING);
    }
    let e = -depth;
    let i = e as i16;
    (i != MISSING && (-f32::from(i)).to_bits() == depth.to_bits()).then_some(i)
}

/// The compact bytes of `relief`.
pub fn encode(relief: &Bathymetry) -> Result<Vec<u8>, CompactError> {
    let values = &relief.depth_m.values;
    let cells: Option<Vec<i16>> = values.iter().map(|&d| as_i16(d)).collect();
    let encoding = if cells.is_some() {
        Encoding::NegatedI16
    } else {
        Encoding::F32
    };
    let header = to_canonical_json(&Header {
        encoding,
        geometry: relief.depth_m.geometry,
        provenance: relief.provenance.clone(),
    })
    .map_err(|e| CompactError::Header(e.to_string()))?;
    let mut out = Vec::with_capacity(16 + header.len() + 4 * values.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(header.len() as u32).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    match cells {
        Some(cells) => cells.iter().for_each(|c| out.extend_from_slice(&c.to_le_bytes())),
        None => values.iter().for_each(|v| out.extend_from_slice(&v.to_le_bytes())),
    }
    Ok(out)
}

fn u32_at(bytes: &[u8], at: usize) -> Result<u32, CompactError> {
    let b = bytes.get(at..at + 4).ok_or(CompactError::Truncated {
        needed: at + 4,
        have: bytes.len(),
    })?;
    Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// The relief held in compact `bytes`.
pub fn decode(bytes: &[u8]) -> Result<Bathymetry, CompactError> {
    if bytes.get(..8) != Some(MAGIC.as_slice()) {
        return Err(CompactError::Magic);
    }
    let version = u32_at(bytes, 8)?;
    if version != VERSION {
        return Err(CompactError::Version(version));
    }
    let header_bytes = u32_at(bytes, 12)? as usize;
    if header_bytes > MAX_HEADER_BYTES {
        return Err(CompactError::Header(format!(
            "{header_bytes} bytes of header; at most {MAX_HEADER_BYTES}"
        )));
    }
    let start = 16 + header_bytes;
    let text = bytes.get(16..start).ok_or(CompactError::Truncated {
        needed: start,
        have: bytes.len(),
    })?;
    let header: Header = serde_json::from_slice(text).map_err(|e| CompactError::Header(e.to_string()))?;
    let g = header.geometry;
    let width = match header.encoding {
        Encoding::NegatedI16 => 2,
        Encoding::F32 => 4,
    };
    let needed = g
        .lat
        .len
        .checked_mul(g.lon.len)
        .and_then(|n| n.checked_mul(width))
        .and_then(|n| n.checked_add(start))
        .ok_or_else(|| CompactError::Header("the grid's size overflows".into()))?;
    if bytes.len() != needed {
        return Err(CompactError::Truncated {
            needed,
            have: bytes.len(),
        });
    }
    let body = &bytes[start..];
    let values = match header.encoding {
        Encoding::NegatedI16 => body
            .chunks_exact(2)
            .map(|c| match i16::from_le_bytes([c[0], c[1]]) {
                MISSING => f32::NAN,
                e => -f32::from(e),
            })
            .collect(),
        Encoding::F32 => body
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
    };
    let depth = Grid2::new("relief", g, values).map_err(|e| CompactError::Grid(e.to_string()))?;
    Bathymetry::new(depth, header.provenance).map_err(|e| CompactError::Grid(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn relief(values: Vec<f32>) -> Bathymetry {
        use glider_core::foundation::grid::RegularAxis;
        let g = GridGeometry {
            lon: RegularAxis::new("lon", -88.0, 0.5, 2).unwrap(),
            lat: RegularAxis::new("lat", 29.0, 0.5, 2).unwrap(),
        };
        let provenance = Provenance::Generator {
            name: "test".into(),
            params: serde_json::Value::Null,
        };
        Bathymetry::new(Grid2::new("t", g, values).unwrap(), provenance).unwrap()
    }

    #[test]
    fn whole_metres_take_two_bytes_a_cell_and_decode_bit_for_bit() {
        let r = relief(vec![-0.0, 3.0, f32::NAN, -1200.0]);
        let bytes = encode(&r).unwrap();
        let back = decode(&bytes).unwrap();
        let bits = |b: &Bathymetry| b.depth_m.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&r));
        assert!(String::from_utf8_lossy(&bytes).contains("\"encoding\":\"negated-i16\""));
    }

    #[test]
    fn fractions_and_plus_zero_fall_back_to_f32() {
        for odd in [0.25_f32, 0.0, 40_000.0] {
            let r = relief(vec![odd, 3.0, 4.0, 5.0]);
            let bytes = encode(&r).unwrap();
            assert!(
                String::from_utf8_lossy(&bytes).contains("\"encoding\":\"f32\""),
                "{odd}"
            );
            assert_eq!(decode(&bytes).unwrap().depth_m.values[0].to_bits(), odd.to_bits());
        }
    }

    #[test]
    fn damaged_bytes_are_named() {
        let bytes = encode(&relief(vec![1.0, 2.0, 3.0, 4.0])).unwrap();
        assert_eq!(decode(b"GLRELIEX"), Err(CompactError::Magic));
        assert!(matches!(
            decode(&bytes[..bytes.len() - 1]),
            Err(CompactError::Truncated { .. })
        ));
        let mut v2 = bytes.clone();
        v2[8] = 2;
        assert_eq!(decode(&v2), Err(CompactError::Version(2)));
        let mut huge = bytes.clone();
        huge[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(decode(&huge), Err(CompactError::Header(_))));
    }
}
