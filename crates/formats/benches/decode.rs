//! Decode throughput and windowed-read memory of the NetCDF reader, on a file given on
//! the command line (scripts/bench.sh makes a 250 MB NetCDF-4 deflate file for it).
//!
//! `cargo bench -p glider_formats --bench decode -- FILE VARIABLE [ROUNDS]` prints one JSON
//! line per measurement:
//! - `full`: every value of VARIABLE streamed through CF decoding from the file on disk
//!   into `inspect`'s statistics ([`variable_stats`]), as MB/s of f32 output values, with
//!   the valid count and mean so the other readers can be checked against the same numbers;
//! - `window`: a 2048 x 2048 window from the middle read to an f32 array, with the peak
//!   heap bytes live during the read over the window's own bytes.
//!
//! Times come from `std::time::Instant` here, natively; the wasm side times the same calls
//! with `performance.now()` (scripts/bench/wasm_decode.cjs).

use glider_formats::Limits;
use glider_formats::inspect::variable_stats;
use glider_formats::netcdf::{Decode, NetCdf};
use peakmem_alloc::{INSTRUMENTED_SYSTEM, PeakMemAlloc, PeakMemAllocTrait};
use std::alloc::System;
use std::time::Instant;

#[global_allocator]
static GLOBAL: &PeakMemAlloc<System> = &INSTRUMENTED_SYSTEM;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let (Some(path), Some(var)) = (args.first(), args.get(1)) else {
        eprintln!("usage: decode FILE VARIABLE [ROUNDS]");
        std::process::exit(2);
    };
    let rounds: usize = args.get(2).and_then(|r| r.parse().ok()).unwrap_or(1);
    let limits = Limits { max_cells: 1 << 34 };
    let path = std::path::Path::new(path);
    // The window first, on a freshly opened file: the peak counts the open and the chunk
    // cache filling up, as a user's first read would.
    GLOBAL.reset_peak_memory();
    let nc = NetCdf::open_path(path, limits).expect("the file opens");
    let shape: Vec<u64> = nc
        .variable_info(var)
        .expect("the variable exists")
        .dims
        .iter()
        .map(|d| d.1)
        .collect();
    let side = 2048u64.min(shape[0]).min(shape[1]);
    let (r0, c0) = ((shape[0] - side) / 2, (shape[1] - side) / 2);
    let window = [r0..r0 + side, c0..c0 + side];
    let t0 = Instant::now();
    let values = nc.read_f32(var, Some(&window), Decode::Cf).expect("the window reads");
    let secs = t0.elapsed().as_secs_f64();
    let peak = GLOBAL.get_peak_memory();
    let bytes = values.len() * 4;
    println!(
        "{{\"reader\":\"native\",\"kind\":\"window\",\"window\":[{side},{side}],\"window_bytes\":{bytes},\"peak_heap_bytes\":{peak},\"peak_over_window\":{:.3},\"seconds\":{secs:.4}}}",
        peak as f64 / bytes as f64
    );
    drop(values);
    for round in 1..=rounds {
        let t0 = Instant::now();
        let stats = variable_stats(&nc, var).expect("the variable decodes");
        let secs = t0.elapsed().as_secs_f64();
        let values: u64 = stats.shape.iter().product();
        let mbps = values as f64 * 4.0 / secs / 1e6;
        let (valid, mean) = (stats.valid.unwrap_or(0), stats.mean.unwrap_or(f64::NAN));
        println!(
            "{{\"round\":{round},\"reader\":\"native\",\"kind\":\"full\",\"values\":{values},\"valid\":{valid},\"mean\":{mean:.9e},\"seconds\":{secs:.4},\"mb_per_s\":{mbps:.1}}}"
        );
    }
}
