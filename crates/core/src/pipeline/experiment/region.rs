//! The Bathymetry stage of an experiment spec: the mission depth grid a [`super::RegionSpec`]
//! gives, the base's own when the window, step and method are unchanged, else cut from the
//! source relief (or the spec's own) and resampled, with the window recorded in the
//! relief's provenance.

use super::{DesignError, ExperimentSpec, MAX_REGION_CELLS, MIN_WINDOW_DEG, RESOLUTION_RANGE_DEG};
use crate::foundation::geo::BoundingBox;
use crate::foundation::grid::GridGeometry;
use crate::pipeline::episode::EpisodePack;
use crate::world::bathymetry::Bathymetry;

/// The mission depth grid of `spec`'s Bathymetry stage.
pub(super) fn bathymetry(
    spec: &ExperimentSpec,
    base: &EpisodePack,
    source: &Bathymetry,
) -> Result<Bathymetry, DesignError> {
    if spec.keeps_base_grid(base) {
        return Ok(base.bathymetry.clone());
    }
    let r = &spec.region;
    let d = BoundingBox::new(
        r.domain.west_deg,
        r.domain.south_deg,
        r.domain.east_deg,
        r.domain.north_deg,
    )?;
    let (w, h) = (d.east_deg - d.west_deg, d.north_deg - d.south_deg);
    if w < MIN_WINDOW_DEG || h < MIN_WINDOW_DEG {
        return Err(DesignError::WindowTooSmall {
            width_deg: w,
            height_deg: h,
        });
    }
    let step = r.resolution_deg;
    if !(step.is_finite() && (RESOLUTION_RANGE_DEG.0..=RESOLUTION_RANGE_DEG.1).contains(&step)) {
        return Err(DesignError::Resolution(step));
    }
    let cells = ((w / step).ceil() as usize + 1) * ((h / step).ceil() as usize + 1);
    if cells > MAX_REGION_CELLS {
        return Err(DesignError::TooManyCells { cells });
    }
    let source = spec.region.relief.as_deref().unwrap_or(source);
    let g = source.geometry();
    if g.lon.start > d.west_deg || g.lon.end() < d.east_deg || g.lat.start > d.south_deg || g.lat.end() < d.north_deg {
        return Err(DesignError::NotCovered {
            source_box: format!(
                "{:.3}..{:.3}°E, {:.3}..{:.3}°N",
                g.lon.start,
                g.lon.end(),
                g.lat.start,
                g.lat.end()
            ),
            window: format!(
                "{:.3}..{:.3}°E, {:.3}..{:.3}°N",
                d.west_deg, d.east_deg, d.south_deg, d.north_deg
            ),
        });
    }
    let windowed = Bathymetry {
        depth_m: source.depth_m.clone(),
        provenance: source.provenance.clone().with_window(d),
    };
    Ok(windowed.resample_with(GridGeometry::covering(&d, step)?, r.reconstruction)?)
}
