//! Random-access byte sources every reader opens through: bytes in memory (a file the
//! page was given), a file natively, or any range reader (a `File` blob read in slices
//! by a Web Worker, HTTP range requests against a statically hosted COG). A counting
//! wrapper reports how many bytes a read actually fetched.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Reads byte ranges of one object.
pub trait RangeSource: Send + Sync {
    /// Total length in bytes.
    fn len(&self) -> u64;

    /// Whether the object is empty.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Exactly `len` bytes from `offset`, or why not.
    fn read_at(&self, offset: u64, len: usize) -> Result<Vec<u8>, String>;

    /// Whether every byte costs a network request (a COG on a web server): importers
    /// then skip hashing the whole object, which would download it, and say so.
    fn is_remote(&self) -> bool {
        false
    }
}

/// A shared source.
pub type Source = Arc<dyn RangeSource>;

/// Bytes held in memory.
#[derive(Debug, Clone)]
pub struct BytesSource(Arc<[u8]>);

impl BytesSource {
    /// Wraps bytes.
    pub fn new(bytes: impl Into<Arc<[u8]>>) -> Self {
        Self(bytes.into())
    }
}

fn slice_range(total: u64, offset: u64, len: usize) -> Result<std::ops::Range<usize>, String> {
    let end = offset.checked_add(len as u64).filter(|&e| e <= total).ok_or_else(|| {
        format!("read of {len} bytes at offset {offset} runs past the end ({total} bytes): the file is truncated")
    })?;
    Ok(offset as usize..end as usize)
}

impl RangeSource for BytesSource {
    fn len(&self) -> u64 {
        self.0.len() as u64
    }

    fn read_at(&self, offset: u64, len: usize) -> Result<Vec<u8>, String> {
        Ok(self.0[slice_range(self.len(), offset, len)?].to_vec())
    }
}

/// A file on disk, read by position (native only).
#[cfg(not(target_arch = "wasm32"))]
#[derive(Debug)]
pub struct FileSource {
    file: std::fs::File,
    len: u64,
}

#[cfg(not(target_arch = "wasm32"))]
impl FileSource {
    /// Opens a file.
    pub fn open(path: &std::path::Path) -> Result<Self, String> {
        let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let len = file.metadata().map_err(|e| e.to_string())?.len();
        Ok(Self { file, len })
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl RangeSource for FileSource {
    fn len(&self) -> u64 {
        self.len
    }

    fn read_at(&self, offset: u64, len: usize) -> Result<Vec<u8>, String> {
        use std::os::unix::fs::FileExt;
        slice_range(self.len, offset, len)?;
        let mut buf = vec![0; len];
        self.file.read_exact_at(&mut buf, offset).map_err(|e| e.to_string())?;
        Ok(buf)
    }
}

/// A source that counts the bytes read through it.
pub struct CountingSource {
    inner: Source,
    bytes: AtomicU64,
    requests: AtomicU64,
}

impl CountingSource {
    /// Wraps a source.
    pub fn new(inner: Source) -> Self {
        Self {
            inner,
            bytes: AtomicU64::new(0),
            requests: AtomicU64::new(0),
        }
    }

    /// Bytes read so far.
    pub fn bytes_read(&self) -> u64 {
        self.bytes.load(Ordering::Relaxed)
    }

    /// Range reads so far.
    pub fn requests(&self) -> u64 {
        self.requests.load(Ordering::Relaxed)
    }
}

impl RangeSource for CountingSource {
    fn len(&self) -> u64 {
        self.inner.len()
    }

    fn read_at(&self, offset: u64, len: usize) -> Result<Vec<u8>, String> {
        self.bytes.fetch_add(len as u64, Ordering::Relaxed);
        self.requests.fetch_add(1, Ordering::Relaxed);
        self.inner.read_at(offset, len)
    }

    fn is_remote(&self) -> bool {
        self.inner.is_remote()
    }
}

/// The NetCDF/HDF5 reader's view of a source.
pub(crate) struct StorageAdapter(pub Source);

impl netcdf_reader::Storage for StorageAdapter {
    fn len(&self) -> u64 {
        self.0.len()
    }

    fn read_range(&self, offset: u64, len: usize) -> hdf5_reader::error::Result<hdf5_reader::storage::StorageBuffer> {
        let total = self.0.len();
        if offset.checked_add(len as u64).is_none_or(|end| end > total) {
            return Err(hdf5_reader::error::Error::UnexpectedEof {
                offset,
                needed: len as u64,
                available: total.saturating_sub(offset),
            });
        }
        let bytes = self.0.read_at(offset, len).map_err(std::io::Error::other)?;
        Ok(hdf5_reader::storage::StorageBuffer::from_vec(bytes))
    }
}

/// The TIFF reader's view of a source.
pub(crate) struct TiffAdapter(pub Source);

impl tiff_reader::source::TiffSource for TiffAdapter {
    fn len(&self) -> u64 {
        self.0.len()
    }

    fn read_exact_at(&self, offset: u64, len: usize) -> Result<Vec<u8>, tiff_reader::TiffError> {
        self.0
            .read_at(offset, len)
            // The reader prints "I/O error reading {what}: {error}": the reason once.
            .map_err(|e| tiff_reader::TiffError::Io(std::io::Error::other(e), "the file".to_owned()))
    }
}

/// Opens a path natively as a source, with its file name.
#[cfg(not(target_arch = "wasm32"))]
pub fn open_path(path: &std::path::Path) -> Result<(String, Source), String> {
    let name = path
        .file_name()
        .map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
    Ok((name, Arc::new(FileSource::open(path)?)))
}
