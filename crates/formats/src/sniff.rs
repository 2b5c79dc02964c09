//! What a file is, from its first bytes: the one check every dispatch uses — `inspect`,
//! the importers' relief and current dispatch ([`crate::import::import_relief_any`],
//! [`crate::import::import_currents_any`]), the CLI and the page's drops — so a file is
//! never read as one thing in one place and another elsewhere.
//!
//! ```
//! use glider_formats::sniff::{FileKind, sniff};
//! assert_eq!(sniff(b"CDF\x01\0\0\0\0"), FileKind::NetCdfClassic);
//! assert_eq!(sniff(b"\x89HDF\r\n\x1a\n"), FileKind::Hdf5);
//! assert_eq!(sniff(b"II*\0\x08\0\0\0"), FileKind::GeoTiff);
//! assert_eq!(sniff(b"dbd_label:    DBD(dinkum_binary_data)file"), FileKind::Slocum);
//! assert_eq!(sniff(b"hello"), FileKind::Unknown);
//! ```

use serde::Serialize;

/// How many leading bytes [`sniff`] looks at (the Slocum header's `dbd_label:`).
pub const HEAD_BYTES: usize = 10;

/// A file's kind, as its first bytes say.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FileKind {
    /// NetCDF classic: CDF-1, 64-bit offset (CDF-2) or CDF-5.
    NetCdfClassic,
    /// HDF5 at offset 0: NetCDF-4 or plain HDF5.
    Hdf5,
    /// TIFF or BigTIFF, either byte order: GeoTIFF and Cloud-Optimized GeoTIFF.
    GeoTiff,
    /// A Slocum glider binary (`.sbd/.tbd/.dbd/.ebd`), which starts with `dbd_label:`.
    Slocum,
    /// A zip archive (the artifact bundle).
    Zip,
    /// None of these. NetCDF-4 files with a user block (HDF5 signature at 512, 1024, …
    /// bytes) land here; the NetCDF reader still finds them.
    Unknown,
}

/// The kind of a file whose first bytes are `head` (at least [`HEAD_BYTES`] of them, or
/// the whole file if shorter).
pub fn sniff(head: &[u8]) -> FileKind {
    match head {
        [b'C', b'D', b'F', 1 | 2 | 5, ..] => FileKind::NetCdfClassic,
        [0x89, b'H', b'D', b'F', ..] => FileKind::Hdf5,
        [b'I', b'I', 42 | 43, 0, ..] | [b'M', b'M', 0, 42 | 43, ..] => FileKind::GeoTiff,
        [b'P', b'K', 3, 4, ..] => FileKind::Zip,
        _ if head.starts_with(b"dbd_label:") => FileKind::Slocum,
        _ => FileKind::Unknown,
    }
}

#[cfg(test)]
mod tests {

    use super::*;

    #[test]
    fn every_tiff_byte_order_and_bigtiff_is_a_geotiff() {
        for head in [b"II*\0", b"MM\0*", b"II+\0", b"MM\0+"] {
            assert_eq!(sniff(head), FileKind::GeoTiff, "{head:?}");
        }
        assert_eq!(sniff(b"II*"), FileKind::Unknown, "three bytes are not a TIFF header");
    }

    #[test]
    fn only_the_three_classic_versions_are_netcdf() {
        assert_eq!(sniff(b"CDF\x02"), FileKind::NetCdfClassic);
        assert_eq!(sniff(b"CDF\x05"), FileKind::NetCdfClassic);
        assert_eq!(sniff(b"CDF\x03"), FileKind::Unknown);
    }
}
