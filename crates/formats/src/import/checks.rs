//! Checks and small transforms every gridded import shares: unstructured meshes
//! refused by name, strictly increasing axes, bottom-up levels put top-down, and the index
//! cover of a window on a sorted axis.

use std::ops::Range;

use crate::cf::ConventionError;
use crate::netcdf::NetCdf;

/// Refuses unstructured (FVCOM, UGRID) meshes, which need a regular or curvilinear grid.
pub(crate) fn refuse_unstructured(nc: &NetCdf) -> Result<(), ConventionError> {
    let dims = nc.dimensions().unwrap_or_default();
    let has_dim = |n: &str| dims.iter().any(|(d, _)| d == n);
    let ugrid = nc
        .variables()
        .unwrap_or_default()
        .iter()
        .any(|v| nc.attr_text(&v.path, "cf_role").as_deref() == Some("mesh_topology"));
    if (has_dim("node") && has_dim("nele") && nc.has_variable("nv")) || ugrid {
        return Err(ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: if ugrid { "a UGRID unstructured mesh".into() } else { "an unstructured FVCOM triangle grid (node, nele, nv)".into() },
            reason: "the range needs a regular or curvilinear grid; interpolate it to one first (e.g. with pyfvcom or xESMF)".into(),
        });
    }
    Ok(())
}

/// Index range of sorted `values` covering `lo..=hi` with one point of margin.
pub(crate) fn cover(values: &[f64], lo: f64, hi: f64) -> Range<usize> {
    let first = values.iter().rposition(|&t| t <= lo).unwrap_or(0);
    let last = values.iter().position(|&t| t >= hi).unwrap_or(values.len() - 1);
    first..(last.max(first) + 1)
}

/// Strictly increasing, or an error naming where it is not.
pub(crate) fn regular_or_increasing(
    nc: &NetCdf,
    var: &str,
    axis: &'static str,
    values: &[f64],
) -> Result<(), ConventionError> {
    for (i, w) in values.windows(2).enumerate() {
        if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
            return Err(ConventionError::NonMonotonic {
                file: nc.name().to_owned(),
                variable: var.to_owned(),
                axis,
                reason: format!("value {} ({}) does not follow value {i} ({})", i + 1, w[1], w[0]),
            });
        }
    }
    Ok(())
}

/// Reverses the depth levels of (time, depth, plane) data read from a file stored
/// bottom-up.
pub(crate) fn reverse_levels(values: &mut [f32], ranges: &[Range<u64>], depth_ax: Option<usize>, plane: usize) {
    let Some(k) = depth_ax else { return };
    let nz = (ranges[k].end - ranges[k].start) as usize;
    let block = nz * plane;
    for chunk in values.chunks_mut(block) {
        for z in 0..nz / 2 {
            let (a, b) = (z * plane, (nz - 1 - z) * plane);
            for c in 0..plane {
                chunk.swap(a + c, b + c);
            }
        }
    }
}
