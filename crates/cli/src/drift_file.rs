//! `glider-range drift-bench --currents FILE`: passive drifters in a real, spatially
//! varying current file, the workload BENCHMARKS.md compares with Parcels 4 and OpenDrift
//! (scripts/bench/parcels_rtofs.py, scripts/bench/opendrift_rtofs.py; scripts/bench.sh
//! runs all three). The field is imported as a mission would import it (any current
//! importer; masked cells 0 m/s, which is what a NaN-filled field gives Parcels), the
//! drifters are seeded on a lattice over the grid's water and advected with RK4 on
//! Parcels' sphere ([`ParcelsSphere`]) through the engine's 4D interpolator, bilinear in
//! space and linear in time for every particle at every stage. A stage that leaves the
//! grid stops the drifter where its step began (Parcels deletes it).

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use glider_core::foundation::geo::LonLat;
use glider_core::foundation::grid::{Support, SupportPolicy};
use glider_core::vehicle::engine::{DrifterStatus, Drifters, Scheme, Space, advect};
use glider_core::world::currents::GriddedCurrent;
use glider_formats::Limits;
use glider_formats::import::{Overrides, import_currents_any, request::ImportRequest};
use glider_formats::netcdf::NetCdf;

use crate::exit::outln;

/// Metres per degree of Parcels' spherical mesh (a nautical mile per minute).
const PARCELS_M_PER_DEG: f64 = 1852.0 * 60.0;
/// The lattice covers the grid less this fraction at each edge.
const MARGIN: f64 = 0.05;

/// Parcels' `mesh="spherical"`: x, y = longitude, latitude (radians) on the sphere of
/// [`PARCELS_M_PER_DEG`], east rates divided by the cosine of latitude. Not the engine's
/// WGS84 ([`glider_core::vehicle::engine::Geographic`]): the comparison needs the same
/// metric on both sides, and the two differ by up to 0.7 % in the north–south scale.
///
/// The cosine is the third of the work at every stage, so near the grid's middle latitude
/// `m` it is taken as cos m cos d − sin m sin d with d = y − m expanded to d⁸ and d⁹
/// (|d| ≤ 0.1 rad, 6° either side: the first term left out is below 3e-17 of it, under
/// half an ulp); farther away, `cos` itself.
struct ParcelsSphere {
    mid_rad: f64,
    cos_mid: f64,
    sin_mid: f64,
}

impl ParcelsSphere {
    /// Metres per radian of Parcels' sphere.
    const R_M: f64 = PARCELS_M_PER_DEG * 180.0 / std::f64::consts::PI;

    fn new(mid_rad: f64) -> Self {
        Self {
            mid_rad,
            cos_mid: mid_rad.cos(),
            sin_mid: mid_rad.sin(),
        }
    }

    #[inline]
    fn cos(&self, y: f64) -> f64 {
        let d = y - self.mid_rad;
        if d.abs() > 0.1 {
            return y.cos();
        }
        // Taylor coefficients as constants: a division per term would cost more than `cos`.
        const C: [f64; 4] = [-1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40_320.0];
        const S: [f64; 4] = [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5_040.0, 1.0 / 362_880.0];
        let d2 = d * d;
        let cos_d = 1.0 + d2 * (C[0] + d2 * (C[1] + d2 * (C[2] + d2 * C[3])));
        let sin_d = d * (1.0 + d2 * (S[0] + d2 * (S[1] + d2 * (S[2] + d2 * S[3]))));
        self.cos_mid * cos_d - self.sin_mid * sin_d
    }
}

impl Space for ParcelsSphere {
    #[inline]
    fn rates(&self, _x: f64, y: f64, u: f64, v: f64) -> (f64, f64) {
        const PER_M: f64 = 1.0 / ParcelsSphere::R_M;
        (u * PER_M / self.cos(y), v * PER_M)
    }
}

/// The file's currents, times counted from `epoch_unix_s`; leaving the grid or its time
/// span is no value.
fn import(nc: &NetCdf, epoch_unix_s: i64) -> Result<GriddedCurrent> {
    let mut req = ImportRequest::whole(epoch_unix_s);
    req.policy = SupportPolicy {
        time: Support::Error,
        depth: Support::Clamp,
        horizontal: Support::Error,
    };
    Ok(import_currents_any(nc, None, &req, &Overrides::default())
        .with_context(|| format!("importing currents from {}", nc.name()))?
        .current)
}

/// `n` start positions (lon, lat radians) on the coarsest square lattice over the grid,
/// less [`MARGIN`], that has `n` points in water (a non-zero current at the first time),
/// in row-major order.
fn seeds(field: &GriddedCurrent, n: usize, t_s: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    let g = &field.axes.geometry;
    let (w, e) = (g.lon.start, g.lon.end());
    let (s, north) = (g.lat.start, g.lat.end());
    let wet = |lon: f64, lat: f64| {
        field
            .sample(LonLat::new(lon.to_radians(), lat.to_radians()), 0.0, t_s)
            .is_ok_and(|v| v != [0.0, 0.0])
    };
    let first = (n as f64).sqrt().ceil() as usize;
    for side in first.max(2)..=first.max(2) * 10 {
        let at =
            |k: usize, a: f64, b: f64| a + (b - a) * (MARGIN + (1.0 - 2.0 * MARGIN) * k as f64 / (side - 1) as f64);
        let (mut x, mut y) = (Vec::with_capacity(n), Vec::with_capacity(n));
        'lattice: for j in 0..side {
            for i in 0..side {
                let (lon, lat) = (at(i, w, e), at(j, s, north));
                if wet(lon, lat) {
                    x.push(lon.to_radians());
                    y.push(lat.to_radians());
                    if x.len() == n {
                        break 'lattice;
                    }
                }
            }
        }
        if x.len() == n {
            return Ok((x, y));
        }
    }
    bail!("too little water on the grid for {n} drifters")
}

/// Runs the workload; prints particle-steps per second and writes the CSVs.
pub fn run(
    path: &Path,
    particles: usize,
    hours: f64,
    dt_s: f64,
    out: Option<&Path>,
    starts: Option<&Path>,
) -> Result<()> {
    if particles == 0 || !(hours > 0.0 && dt_s > 0.0) {
        bail!("--particles, --hours and --dt must be positive");
    }
    let nc = NetCdf::open_path(path, Limits::default()).with_context(|| format!("reading {}", path.display()))?;
    // Times from the file's first, so interpolation weights keep their precision.
    let first_unix_s = import(&nc, 0)?.axes.time_s.values[0];
    let field = import(&nc, first_unix_s.floor() as i64)?;
    let t0_s = field.axes.time_s.values[0];
    let (x, y) = seeds(&field, particles, t0_s)?;
    if let Some(p) = starts {
        let mut text = String::from("lon_deg,lat_deg\n");
        for (lon, lat) in x.iter().zip(&y) {
            let _ = writeln!(text, "{},{}", lon.to_degrees(), lat.to_degrees());
        }
        std::fs::write(p, text).with_context(|| format!("writing {}", p.display()))?;
    }
    let mut d = Drifters::new(x, y, 0.0);
    let steps = (hours * 3600.0 / dt_s).round() as usize;
    let start = Instant::now();
    let g = &field.axes.geometry.lat;
    let space = ParcelsSphere::new((0.5 * (g.start + g.end())).to_radians());
    advect(&space, &field, &mut d, t0_s, dt_s, steps, Scheme::Rk4);
    let elapsed = start.elapsed().as_secs_f64();
    let rate = (particles * steps) as f64 / elapsed;
    let kept = d.status.iter().filter(|s| **s == DrifterStatus::Active).count();
    outln!(
        "glider-range: {particles} particles x {steps} steps in {elapsed:.3} s = {rate:.4e} particle-steps/s (one thread; {kept} still on the grid)"
    );
    if let Some(p) = out {
        let mut text = String::from("lon_deg,lat_deg,status\n");
        for i in 0..d.len() {
            let status = if d.status[i] == DrifterStatus::Active {
                "active"
            } else {
                "out"
            };
            let _ = writeln!(text, "{},{},{status}", d.x[i].to_degrees(), d.y[i].to_degrees());
        }
        std::fs::write(p, text).with_context(|| format!("writing {}", p.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The expanded cosine is the cosine to an ulp or two across its band, and `cos` beyond.
    #[test]
    fn the_sphere_cosine_is_the_cosine() {
        let s = ParcelsSphere::new(48.1f64.to_radians());
        for k in -700..=700 {
            let y = (48.1 + k as f64 * 0.01).to_radians();
            let (got, want) = (s.cos(y), y.cos());
            assert!(
                (got - want).abs() <= 4.0 * f64::EPSILON * want.abs(),
                "{y}: {got} vs {want}"
            );
        }
    }

    /// A drifter in a steady uniform eastward current of 1 m/s on Parcels' sphere moves
    /// along its parallel by the current times the time, in degrees of 1852 × 60 m.
    #[test]
    fn a_uniform_current_moves_a_drifter_by_the_closed_form() {
        use glider_core::vehicle::engine::FnFlow;
        let lat = 48.0f64.to_radians();
        let s = ParcelsSphere::new(lat);
        let mut d = Drifters::new(vec![-125.0f64.to_radians()], vec![lat], 0.0);
        advect(
            &s,
            &FnFlow(|_, _, _, _| Some([1.0, 0.0])),
            &mut d,
            0.0,
            300.0,
            576,
            Scheme::Rk4,
        );
        let want_deg = -125.0 + 172_800.0 / (PARCELS_M_PER_DEG * lat.cos());
        assert!(
            (d.x[0].to_degrees() - want_deg).abs() < 1e-9,
            "{} vs {want_deg}",
            d.x[0].to_degrees()
        );
        assert_eq!(d.y[0], lat);
    }
}
