//! # glider_web_files
//!
//! The wasm-bindgen surface of glider-range's file readers, called from the page's files
//! worker only: inspecting dropped files and remote COGs (`files`), importing relief,
//! currents, science fields and plans for the tabs (`imports`), and the field audit
//! (`audit`). They are a wasm of their own so the science worker starts without the
//! NetCDF, HDF5, GeoTIFF and Slocum readers (they were two thirds of its code): the page
//! loads this module the first time a file is read. Errors become `JsError` here, once,
//! with the reader's message.

use wasm_bindgen::prelude::*;

mod audit;
mod files;
mod imports;
pub use files::{WebGeoTiff, WebNetCdf, inspect_file_bytes, inspect_file_range};

fn js(e: impl core::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// The text of the sensor-list cache `<crc>.cac` among dropped `(name, text)` files: the
/// name's last path part, any case, as Slocum writes caches on either file system.
fn find_cache<'a>(caches: impl IntoIterator<Item = (&'a str, &'a str)>, crc: &str) -> Option<String> {
    caches
        .into_iter()
        .find(|(n, _)| {
            let n = n.rsplit('/').next().unwrap_or(n).to_ascii_lowercase();
            n.strip_suffix(".cac")
                .is_some_and(|stem| stem.eq_ignore_ascii_case(crc))
        })
        .map(|(_, t)| t.to_string())
}
