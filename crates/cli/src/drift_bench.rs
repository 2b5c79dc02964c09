//! `glider-range drift-bench`: the passive-drifter throughput workloads compared against
//! Parcels in BENCHMARKS.md (scripts/bench.sh runs both sides).
//!
//! * Default: Parcels' moving-eddy field (U, V every minute as `f32`, linear in time,
//!   spatially uniform) frozen onto a glider-range grid and sampled through the same 4D
//!   interpolator the engine uses; N drifters advected with RK4 in a flat metric plane,
//!   like Parcels' `mesh="flat"`.
//! * `--currents FILE`: a real, spatially varying field (any current importer; masked cells
//!   are 0 m/s, as Parcels takes a NaN-filled field), N drifters seeded on a lattice over
//!   the grid's water, RK4 on Parcels' sphere (1852 × 60 m per degree: the metric Parcels'
//!   `mesh="spherical"` uses, so positions can agree to rounding), bilinear in space and
//!   linear in time per particle and stage; a drifter whose stage leaves the grid stops
//!   there (Parcels deletes it). Start and final positions go to CSV.

use crate::exit::outln;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use glider_core::foundation::geo::{GeoPoint, LonLat};
use glider_core::foundation::grid::{Axes4, GridGeometry, PointsAxis, RegularAxis, SupportPolicy};
use glider_core::vehicle::engine::{BatchFlow, Drifters, Planar, Sampler, Scheme, advect};
use glider_core::world::currents::{AnalyticCurrent, CurrentSlice, GriddedCurrent};

/// Arguments of `drift-bench`.
#[derive(Debug, clap::Args)]
pub struct DriftArgs {
    /// Number of drifters.
    #[arg(long, default_value_t = 100_000)]
    particles: usize,
    /// Simulated hours.
    #[arg(long, default_value_t = 24.0)]
    hours: f64,
    /// RK4 step (s).
    #[arg(long, default_value_t = 300.0)]
    dt: f64,
    /// Write final positions here: x_m,y_m (moving eddy) or lon_deg,lat_deg,status
    /// (`--currents`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Drift in this current file (NetCDF, any importer) instead of the moving eddy.
    #[arg(long)]
    currents: Option<PathBuf>,
    /// With `--currents`: write the start positions (lon_deg,lat_deg) here.
    #[arg(long)]
    starts: Option<PathBuf>,
}

/// `glider-range drift-bench`.
pub fn drift(args: &DriftArgs) -> Result<()> {
    match &args.currents {
        Some(file) => crate::drift_file::run(
            file,
            args.particles,
            args.hours,
            args.dt,
            args.out.as_deref(),
            args.starts.as_deref(),
        ),
        None => run(args.particles, args.hours, args.dt, args.out.as_deref()).map(|_| ()),
    }
}

/// Runs the workload and writes final positions; returns particle-steps per second.
fn run(particles: usize, hours: f64, dt_s: f64, out: Option<&Path>) -> Result<f64> {
    let minutes = (hours * 60.0).ceil() as usize + 60;
    let axes = Axes4 {
        time_s: PointsAxis::new("time", (0..minutes).map(|k| k as f64 * 60.0).collect())?,
        depth_m: PointsAxis::single(0.0),
        geometry: GridGeometry {
            lon: RegularAxis::new("lon", 0.0, 1.0, 2)?,
            lat: RegularAxis::new("lat", 0.0, 1.0, 2)?,
        },
    };
    let eddy = AnalyticCurrent::MovingEddy {
        u0_mps: 0.3,
        ug_mps: 0.04,
        f_per_s: 1e-4,
    };
    let field = eddy.materialize(axes, SupportPolicy::default())?;
    // The field is uniform in space: every drifter samples it at one grid point.
    let at = GeoPoint::new(0.5, 0.5).to_lonlat("sample point")?;
    let x0: Vec<f64> = (0..particles)
        .map(|i| {
            if particles > 1 {
                2000.0 + 13_000.0 * i as f64 / (particles - 1) as f64
            } else {
                2000.0
            }
        })
        .collect();
    let mut d = Drifters::new(x0, vec![12_500.0; particles], 0.0);
    let steps = (hours * 3600.0 / dt_s).round() as usize;
    let start = Instant::now();
    advect(&Planar, &FixedPoint(&field, at), &mut d, 0.0, dt_s, steps, Scheme::Rk4);
    let elapsed = start.elapsed().as_secs_f64();
    let rate = (particles * steps) as f64 / elapsed;
    outln!(
        "glider-range: {particles} particles x {steps} steps in {elapsed:.3} s = {rate:.4e} particle-steps/s (one thread)"
    );
    if let Some(out) = out {
        let mut text = String::from("x_m,y_m\n");
        for (x, y) in d.x.iter().zip(&d.y) {
            text.push_str(&format!("{x},{y}\n"));
        }
        std::fs::write(out, text).with_context(|| format!("writing {}", out.display()))?;
    }
    Ok(rate)
}

/// A spatially uniform gridded field seen from a flat plane: every (x, y) samples the
/// grid at one point, through the full time/depth/horizontal interpolator.
struct FixedPoint<'a>(&'a GriddedCurrent, LonLat);

struct FixedAt<'a>(CurrentSlice<'a>, LonLat);

impl Sampler for FixedAt<'_> {
    fn sample(&self, _x: f64, _y: f64) -> Option<[f64; 2]> {
        self.0.velocity(self.1).ok()
    }
}

impl BatchFlow for FixedPoint<'_> {
    type At<'b>
        = FixedAt<'b>
    where
        Self: 'b;
    fn at(&self, depth_m: f64, t_s: f64) -> Option<Self::At<'_>> {
        Some(FixedAt(self.0.at(depth_m, t_s).ok()?, self.1))
    }
}
