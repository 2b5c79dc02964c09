//! NetCDF files of every kind: classic CDF-1, 64-bit offset CDF-2, CDF-5, NetCDF-4 and
//! NetCDF-4 classic model (HDF5 with chunking, deflate, shuffle, groups, dense attributes).
//!
//! **Reader choice.** `netcdf-reader` 0.12.1 (pinned) reads all five kinds in pure Rust,
//! builds for wasm32, and opens a file through a random-access `Storage` so only the
//! header and the hyperslab asked for are read: a 500 MB file need not sit in memory,
//! natively ([`NetCdf::open_path`]) or in the page (a `Storage` over a `File` blob).
//! `netcdf3` 0.6 reads only CDF-1/2, allocates a variable whole before reading it, and
//! needs the bytes in memory, so it was dropped. `hdf5-reader` (the same project) is
//! used directly only to describe HDF5 files whose NetCDF metadata cannot be rebuilt.
//!
//! Two checks are ours because netCDF-C makes them and the crate does not: classic
//! variable data must not overlap (netCDF-C's `NC_check_voffs`, which rejects the bad
//! CDF-5 header), and every read is held to a cell limit before anything is allocated.

mod decode;
mod describe;
mod read;

use std::sync::Arc;

use netcdf_reader::{NcFile, NcFormat, NcMetadataMode, NcOpenOptions, NcType, NcVariable};
use serde::Serialize;

pub use decode::{CfDecode, Decode};
pub use describe::{Hdf5Dataset, hdf5_outline};
pub(crate) use netcdf_reader::DynStorage;

use crate::Limits;
use crate::source::{BytesSource, Source, StorageAdapter};

/// Chunk cache for NetCDF-4 reads. Reads walk chunk-aligned blocks (see
/// `decode::blocks`), so each chunk is decompressed once without the cache; it only
/// serves small re-reads (coordinates, neighbouring windows) and stays small next to the
/// windows the importers read.
const CHUNK_CACHE_BYTES: usize = 2 * 1024 * 1024;

/// Whether a reader's message says it ran out of bytes (hdf5-reader's wording, or ours).
pub(crate) fn is_truncation(message: &str) -> bool {
    message.contains("unexpected end of data") || message.contains("truncated")
}

/// Errors opening or reading a NetCDF file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetCdfError {
    /// The bytes are not a NetCDF file the reader can open (magic, version, header).
    #[error("{file}: not a readable NetCDF file: {reason}")]
    Open {
        /// File name.
        file: String,
        /// What the reader found wrong.
        reason: String,
    },
    /// A classic header places one variable's data inside another's (netCDF-C rejects it).
    #[error(
        "{file}: corrupt header: variable `{variable}` data begins at byte {begin}, inside the \
         data of `{previous}` which ends at byte {previous_end}"
    )]
    OverlappingData {
        /// File name.
        file: String,
        /// The variable that starts too early.
        variable: String,
        /// Its declared start.
        begin: u64,
        /// The variable before it.
        previous: String,
        /// Where that variable's data ends.
        previous_end: u64,
    },
    /// A classic header declares more data than the file holds: the file was cut short.
    #[error(
        "{file}: the file is truncated ({bytes} bytes): the header places the data of `{variable}` \
         up to byte {needs}"
    )]
    Truncated {
        /// File name.
        file: String,
        /// The first variable whose data lies past the end.
        variable: String,
        /// Where its data ends, by the header.
        needs: u64,
        /// The file's length.
        bytes: u64,
    },
    /// Reading a variable failed (truncated file, bad chunk, unsupported filter).
    #[error("{file}: cannot read `{variable}`: {reason}")]
    Read {
        /// File name.
        file: String,
        /// Variable.
        variable: String,
        /// Library message.
        reason: String,
    },
    /// The variable does not exist.
    #[error("{file}: no variable `{variable}`; it has: {}", available.join(", "))]
    UnknownVariable {
        /// File name.
        file: String,
        /// Requested name.
        variable: String,
        /// Numeric variables in the file.
        available: Vec<String>,
    },
    /// The variable's type holds no numbers the importers can use.
    #[error("{file}: `{variable}` has type {dtype}, which holds no plain numbers")]
    NotNumeric {
        /// File name.
        file: String,
        /// Variable.
        variable: String,
        /// Its type, named.
        dtype: String,
    },
    /// A read would exceed the configured cell limit.
    #[error("{file}: reading `{variable}` needs {cells} values, over the limit of {limit}")]
    TooLarge {
        /// File name.
        file: String,
        /// Variable.
        variable: String,
        /// Values the read needs.
        cells: u128,
        /// Configured limit.
        limit: u64,
    },
    /// The requested window does not fit the variable.
    #[error("{file}: window for `{variable}`: {reason}")]
    BadWindow {
        /// File name.
        file: String,
        /// Variable.
        variable: String,
        /// What is wrong.
        reason: String,
    },
}

/// The five NetCDF kinds, as `ncdump -k` names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum NetCdfKind {
    /// CDF-1.
    #[serde(rename = "classic")]
    Classic,
    /// CDF-2.
    #[serde(rename = "64-bit offset")]
    Offset64,
    /// CDF-5.
    #[serde(rename = "cdf5")]
    Cdf5,
    /// HDF5-backed NetCDF-4.
    #[serde(rename = "netCDF-4")]
    Netcdf4,
    /// HDF5-backed, restricted to the classic data model.
    #[serde(rename = "netCDF-4 classic model")]
    Netcdf4Classic,
}

impl NetCdfKind {
    /// The name `ncdump -k` prints.
    pub fn label(self) -> &'static str {
        match self {
            Self::Classic => "classic",
            Self::Offset64 => "64-bit offset",
            Self::Cdf5 => "cdf5",
            Self::Netcdf4 => "netCDF-4",
            Self::Netcdf4Classic => "netCDF-4 classic model",
        }
    }
}

/// A variable's name (a `/`-separated path in NetCDF-4 groups), dimensions and type.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableInfo {
    /// Path relative to the root group.
    pub path: String,
    /// Dimension names and lengths, slowest first.
    pub dims: Vec<(String, u64)>,
    /// Type name as CDL writes it (`float`, `short`, `compound`, ...).
    pub dtype: String,
    /// Whether the values are plain numbers.
    pub numeric: bool,
}

impl VariableInfo {
    fn of(path: String, v: &NcVariable) -> Self {
        Self {
            path,
            dims: v
                .dimensions
                .iter()
                .map(|d| (clean_name(&d.name).to_owned(), d.size))
                .collect(),
            dtype: type_name(&v.dtype),
            numeric: is_numeric(&v.dtype),
        }
    }

    /// Lengths of the dimensions.
    pub fn shape(&self) -> Vec<u64> {
        self.dims.iter().map(|d| d.1).collect()
    }
}

/// An open NetCDF file.
pub struct NetCdf {
    name: String,
    file: NcFile,
    /// The same file seen as HDF5 (NetCDF-4 kinds only), for the chunk layout that
    /// `netcdf-reader` does not expose.
    hdf5: Option<hdf5_reader::Hdf5File>,
    source: Source,
    limits: Limits,
}

impl std::fmt::Debug for NetCdf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NetCdf")
            .field("name", &self.name)
            .field("kind", &self.kind())
            .finish()
    }
}

/// CDL name of a type.
pub(crate) fn type_name(t: &NcType) -> String {
    match t {
        NcType::Byte => "byte".into(),
        NcType::Char => "char".into(),
        NcType::Short => "short".into(),
        NcType::Int => "int".into(),
        NcType::Float => "float".into(),
        NcType::Double => "double".into(),
        NcType::UByte => "ubyte".into(),
        NcType::UShort => "ushort".into(),
        NcType::UInt => "uint".into(),
        NcType::Int64 => "int64".into(),
        NcType::UInt64 => "uint64".into(),
        NcType::String => "string".into(),
        NcType::Enum { base, .. } => format!("enum of {}", type_name(base)),
        NcType::Compound { fields, .. } => {
            let names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
            format!("compound {{{}}}", names.join(", "))
        }
        NcType::Opaque { size, .. } => format!("opaque({size})"),
        NcType::Array { base, .. } => format!("array of {}", type_name(base)),
        NcType::VLen { base } => format!("vlen of {}", type_name(base)),
    }
}

/// A name as netCDF-C reads it: up to the first NUL.
fn clean_name(name: &str) -> &str {
    name.split('\0').next().unwrap_or(name)
}

fn is_numeric(t: &NcType) -> bool {
    matches!(
        t,
        NcType::Byte
            | NcType::Short
            | NcType::Int
            | NcType::Float
            | NcType::Double
            | NcType::UByte
            | NcType::UShort
            | NcType::UInt
            | NcType::Int64
            | NcType::UInt64
    )
}

fn options(limits: &Limits) -> NcOpenOptions {
    NcOpenOptions {
        chunk_cache_bytes: CHUNK_CACHE_BYTES,
        // Lossy keeps a file open whose one attribute is not UTF-8, as netCDF-C does.
        metadata_mode: NcMetadataMode::Lossy,
        max_read_bytes: usize::try_from(limits.max_cells.saturating_mul(8)).unwrap_or(usize::MAX),
        ..NcOpenOptions::default()
    }
}

impl NetCdf {
    /// Opens a file from its bytes.
    ///
    /// ```
    /// use glider_formats::{Limits, netcdf::{NetCdf, NetCdfKind}};
    /// let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/gom_etopo5.nc")).unwrap();
    /// let nc = NetCdf::from_bytes("gom_etopo5.nc", bytes, Limits::default()).unwrap();
    /// assert_eq!(nc.kind(), NetCdfKind::Classic);
    /// assert_eq!(nc.variable_info("elevation").unwrap().shape(), vec![157, 216]);
    /// ```
    pub fn from_bytes(name: &str, bytes: Vec<u8>, limits: Limits) -> Result<Self, NetCdfError> {
        Self::open(name, Arc::new(BytesSource::new(bytes)), limits)
    }

    /// Opens a file natively without reading it whole: only the header and the windows
    /// asked for are read.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn open_path(path: &std::path::Path, limits: Limits) -> Result<Self, NetCdfError> {
        let (name, source) = crate::source::open_path(path).map_err(|reason| NetCdfError::Open {
            file: path.display().to_string(),
            reason,
        })?;
        Self::open(&name, source, limits)
    }

    /// Opens a file from any random-access source (bytes, a file, range requests).
    pub fn open(name: &str, source: Source, limits: Limits) -> Result<Self, NetCdfError> {
        let open_err = |reason: String| NetCdfError::Open {
            file: name.to_owned(),
            reason,
        };
        let storage: DynStorage = Arc::new(StorageAdapter(Arc::clone(&source)));
        let file = NcFile::from_storage_with_options(Arc::clone(&storage), options(&limits))
            .map_err(|e| open_err(e.to_string()))?;
        let hdf5 = if file.as_classic().is_none() {
            hdf5_reader::Hdf5File::from_storage(storage).ok()
        } else {
            None
        };
        let nc = Self {
            name: name.to_owned(),
            file,
            hdf5,
            source,
            limits,
        };
        if nc.file.as_classic().is_some() {
            nc.check_classic_offsets()?;
        }
        Ok(nc)
    }

    /// File name, as given.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Chunk shape of a chunked NetCDF-4 variable (`None` for contiguous and classic ones).
    pub fn chunk_shape(&self, variable: &str) -> Option<Vec<u64>> {
        let (stored, v) = self.raw_variable(variable).ok()?;
        let chunks = self.hdf5.as_ref()?.dataset(&stored).ok()?.chunks()?;
        // HDF5 layout messages may append the element size as one more "dimension".
        Some(chunks.iter().take(v.dimensions.len()).map(|&c| u64::from(c)).collect())
    }

    /// The limits reads are held to.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// The HDF5 datasets of a NetCDF-4 file, for describing one whose NetCDF metadata
    /// cannot be rebuilt.
    pub fn hdf5_outline(&self) -> Result<Vec<Hdf5Dataset>, String> {
        hdf5_outline(Arc::new(StorageAdapter(Arc::clone(&self.source))))
    }

    /// `sha256:<hex>` of the whole file, read through the storage in pieces.
    pub fn sha256(&self) -> Result<String, NetCdfError> {
        crate::storage_sha256(self.source.as_ref()).map_err(|e| self.read_err("(checksum)", e))
    }

    /// Which of the five kinds.
    pub fn kind(&self) -> NetCdfKind {
        match self.file.format() {
            NcFormat::Classic => NetCdfKind::Classic,
            NcFormat::Offset64 => NetCdfKind::Offset64,
            NcFormat::Cdf5 => NetCdfKind::Cdf5,
            NcFormat::Nc4 => NetCdfKind::Netcdf4,
            NcFormat::Nc4Classic => NetCdfKind::Netcdf4Classic,
        }
    }

    fn read_err(&self, variable: &str, e: impl std::fmt::Display) -> NetCdfError {
        NetCdfError::Read {
            file: self.name.clone(),
            variable: variable.to_owned(),
            reason: e.to_string(),
        }
    }

    /// netCDF-C's rule for classic headers: in file order, each fixed-size variable's data
    /// starts at or after the end of the one before; record variables likewise within a
    /// record. And every variable's data must lie within the file: a header that places it
    /// past the end is a truncated file, named so before any value is read.
    fn check_classic_offsets(&self) -> Result<(), NetCdfError> {
        let vars = self.file.variables().map_err(|e| self.read_err("(header)", e))?;
        let bytes = self.source.len();
        // The bytes of one variable's data (of one record, for a record variable).
        let vlen = |v: &NcVariable, record: bool| -> u128 {
            let size = v.dtype.size().unwrap_or(1) as u128;
            let dims = v
                .dimensions
                .iter()
                .skip(usize::from(record))
                .map(|d| u128::from(d.size));
            dims.product::<u128>() * size
        };
        let padded = |len: u128| len + (4 - len % 4) % 4;
        let records: Vec<&NcVariable> = vars.iter().filter(|v| v.is_record_var).collect();
        // netCDF-C does not pad the record of a file with one record variable.
        let record_size: u128 = match records.as_slice() {
            [only] => vlen(only, true),
            all => all.iter().map(|v| padded(vlen(v, true))).sum(),
        };
        let numrecs = records
            .first()
            .and_then(|v| v.dimensions.first())
            .map_or(0, |d| u128::from(d.size));
        // Overlapping data is the header's own contradiction, reported before truncation.
        let mut past_end: Option<NetCdfError> = None;
        for record in [false, true] {
            let mut previous: Option<(&str, u64)> = None;
            for v in vars.iter().filter(|v| v.is_record_var == record) {
                let len = vlen(v, record);
                if let Some((prev, prev_end)) = previous
                    && v.data_offset < prev_end
                {
                    return Err(NetCdfError::OverlappingData {
                        file: self.name.clone(),
                        variable: v.name.clone(),
                        begin: v.data_offset,
                        previous: prev.to_owned(),
                        previous_end: prev_end,
                    });
                }
                let last = if record {
                    (numrecs > 0).then(|| u128::from(v.data_offset) + (numrecs - 1) * record_size + len)
                } else {
                    Some(u128::from(v.data_offset) + len)
                };
                if let Some(end) = last.filter(|&end| len > 0 && end > u128::from(bytes))
                    && past_end.is_none()
                {
                    past_end = Some(NetCdfError::Truncated {
                        file: self.name.clone(),
                        variable: clean_name(&v.name).to_owned(),
                        needs: u64::try_from(end).unwrap_or(u64::MAX),
                        bytes,
                    });
                }
                let end = u64::try_from(u128::from(v.data_offset) + padded(len)).unwrap_or(u64::MAX);
                previous = Some((&v.name, end));
            }
        }
        past_end.map_or(Ok(()), Err)
    }

    /// (clean path, stored path, variable) for every variable. Classic headers may pad
    /// names with NULs, which netCDF-C reads as C strings; the clean path drops them.
    fn all_variables(&self) -> Result<Vec<(String, String, &NcVariable)>, NetCdfError> {
        let root = self.file.root_group().map_err(|e| self.read_err("(metadata)", e))?;
        let mut out = Vec::new();
        let mut stack = vec![(String::new(), String::new(), root)];
        while let Some((clean, stored, group)) = stack.pop() {
            for v in &group.variables {
                out.push((
                    format!("{clean}{}", clean_name(&v.name)),
                    format!("{stored}{}", v.name),
                    v,
                ));
            }
            for g in group.groups.iter().rev() {
                stack.push((
                    format!("{clean}{}/", clean_name(&g.name)),
                    format!("{stored}{}/", g.name),
                    g,
                ));
            }
        }
        Ok(out)
    }

    /// The stored path and variable of a clean path.
    fn resolve(&self, name: &str) -> Option<(String, &NcVariable)> {
        if let Ok(v) = self.file.variable(name) {
            return Some((name.to_owned(), v));
        }
        self.all_variables()
            .ok()?
            .into_iter()
            .find(|(clean, _, _)| clean == name)
            .map(|(_, stored, v)| (stored, v))
    }

    /// Every variable in every group, in file order, groups after their parent.
    pub fn variables(&self) -> Result<Vec<VariableInfo>, NetCdfError> {
        Ok(self
            .all_variables()?
            .into_iter()
            .map(|(path, _, v)| VariableInfo::of(path, v))
            .collect())
    }

    /// Every dimension in every group, with its length (group paths prefixed).
    pub fn dimensions(&self) -> Result<Vec<(String, u64)>, NetCdfError> {
        let root = self.file.root_group().map_err(|e| self.read_err("(metadata)", e))?;
        let mut out = Vec::new();
        let mut stack = vec![(String::new(), root)];
        while let Some((prefix, group)) = stack.pop() {
            out.extend(
                group
                    .dimensions
                    .iter()
                    .map(|d| (format!("{prefix}{}", clean_name(&d.name)), d.size)),
            );
            for g in group.groups.iter().rev() {
                stack.push((format!("{prefix}{}/", clean_name(&g.name)), g));
            }
        }
        Ok(out)
    }

    pub(crate) fn raw_variable(&self, name: &str) -> Result<(String, &NcVariable), NetCdfError> {
        self.resolve(name).ok_or_else(|| NetCdfError::UnknownVariable {
            file: self.name.clone(),
            variable: name.to_owned(),
            available: self
                .variables()
                .unwrap_or_default()
                .into_iter()
                .filter(|v| v.numeric)
                .map(|v| v.path)
                .collect(),
        })
    }

    /// Whether the file has a variable at this path.
    pub fn has_variable(&self, name: &str) -> bool {
        self.resolve(name).is_some()
    }

    /// Dimensions and type of one variable.
    pub fn variable_info(&self, name: &str) -> Result<VariableInfo, NetCdfError> {
        let (_, v) = self.raw_variable(name)?;
        Ok(VariableInfo::of(name.to_owned(), v))
    }

    /// A text attribute of a variable (trimmed), if present.
    pub fn attr_text(&self, variable: &str, attr: &str) -> Option<String> {
        let (_, v) = self.resolve(variable)?;
        v.attribute(attr)?
            .value
            .as_string()
            .map(|s| s.trim_matches(char::from(0)).trim().to_owned())
    }

    /// A numeric attribute of a variable, as f64 values.
    pub fn attr_numbers(&self, variable: &str, attr: &str) -> Option<Vec<f64>> {
        self.resolve(variable)?.1.attribute(attr)?.value.as_f64_vec()
    }

    /// A character or string variable as text (trailing NULs and spaces dropped).
    pub fn read_text(&self, variable: &str) -> Option<String> {
        let (stored, _) = self.resolve(variable)?;
        let text = self
            .file
            .read_variable_as_string(&stored)
            .ok()
            .or_else(|| self.file.read_variable_as_strings(&stored).ok().map(|v| v.join(" ")))?;
        Some(text.trim_end_matches(['\0', ' ']).to_owned())
    }

    /// A global text attribute, if present.
    pub fn global_text(&self, attr: &str) -> Option<String> {
        self.file
            .global_attribute(attr)
            .ok()?
            .value
            .as_string()
            .map(|s| s.trim().to_owned())
    }
}
