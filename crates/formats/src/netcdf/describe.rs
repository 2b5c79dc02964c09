//! An HDF5-level outline (datasets, shapes, types) for NetCDF-4 files whose NetCDF
//! metadata cannot be rebuilt, such as a compound `_FillValue` stored as a shared
//! datatype. `inspect` still describes them; the importers refuse them by construct.

use hdf5_reader::{Datatype, Hdf5File};

use super::DynStorage;

/// One dataset found by walking the HDF5 groups.
#[derive(Debug, Clone, PartialEq)]
pub struct Hdf5Dataset {
    /// Path from the root group.
    pub path: String,
    /// Dimension lengths.
    pub shape: Vec<u64>,
    /// Type, named as CDL would (`compound {a, b}`, `float`, ...).
    pub dtype: String,
}

fn datatype_name(t: &Datatype) -> String {
    match t {
        Datatype::FixedPoint { size, signed, .. } => match (size, signed) {
            (1, true) => "byte".into(),
            (1, false) => "ubyte".into(),
            (2, true) => "short".into(),
            (2, false) => "ushort".into(),
            (4, true) => "int".into(),
            (4, false) => "uint".into(),
            (8, true) => "int64".into(),
            (8, false) => "uint64".into(),
            (n, s) => format!("{}int{}", if *s { "" } else { "u" }, u32::from(*n) * 8),
        },
        Datatype::FloatingPoint { size: 4, .. } => "float".into(),
        Datatype::FloatingPoint { size: 8, .. } => "double".into(),
        Datatype::FloatingPoint { size, .. } => format!("float{}", u32::from(*size) * 8),
        Datatype::String { .. } => "string".into(),
        Datatype::Compound { fields, .. } => {
            let names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
            format!("compound {{{}}}", names.join(", "))
        }
        Datatype::Array { base, .. } => format!("array of {}", datatype_name(base)),
        Datatype::Enum { base, .. } => format!("enum of {}", datatype_name(base)),
        Datatype::VarLen { base, .. } => format!("vlen of {}", datatype_name(base)),
        Datatype::Opaque { size, .. } => format!("opaque({size})"),
        Datatype::Reference { .. } => "reference".into(),
        _ => "unknown".into(),
    }
}

/// Lists the datasets of an HDF5 file, depth first, skipping NetCDF's dimension-scale
/// placeholders.
pub fn hdf5_outline(storage: DynStorage) -> Result<Vec<Hdf5Dataset>, String> {
    let file = Hdf5File::from_storage(storage).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    let mut stack = vec![(String::new(), file.root_group().map_err(|e| e.to_string())?)];
    while let Some((prefix, group)) = stack.pop() {
        let (groups, datasets) = group.members().map_err(|e| e.to_string())?;
        for d in datasets {
            out.push(Hdf5Dataset {
                path: format!("{prefix}{}", d.name()),
                shape: d.shape().to_vec(),
                dtype: datatype_name(d.dtype()),
            });
        }
        for g in groups.into_iter().rev() {
            let p = format!("{prefix}{}/", g.name());
            stack.push((p, g));
        }
    }
    Ok(out)
}
