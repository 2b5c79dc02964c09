//! # glider_view
//!
//! The Mission View: a wgpu 3D view of the mission's bathymetry, science fields, current
//! vectors, plans and executed 4D trajectories. It runs natively (Vulkan through lavapipe,
//! or GL through EGL, for tests and figures) and in the page (WebGL2 everywhere, WebGPU
//! where the browser has it) from an OffscreenCanvas in its own worker (the `web` module,
//! built for wasm32 only).
//!
//! ## Frame
//! A [`scene::Scene`] holds degrees and metres as the core writes them; the renderer draws
//! in a local frame ([`scene::LocalFrame`]): x east and y north in metres from the terrain
//! centre, z up (z = −depth), with the vertical exaggeration applied to z in the shaders.
//! Headings (the camera's too) are clockwise from north.
//!
//! ## Boundary
//! The view reads frozen inputs and outputs and computes nothing the evaluator uses. Its
//! [`ViewSettings`] and [`camera::Camera`] exist only here: no experiment spec, episode or
//! artifact contains them, so no display choice can change a fingerprint.
//!
//! ```no_run
//! # async fn demo() -> Result<(), glider_view::ViewError> {
//! let scene = glider_view::fixtures::terrain_and_track();
//! let mut view = glider_view::MissionView::offscreen(480, 320).await?;
//! view.set_scene(scene)?;
//! let image = view.render_image()?;
//! assert_eq!(image.rgba.len(), 480 * 320 * 4);
//! # Ok(()) }
//! ```

pub mod camera;
pub mod colormap;
pub mod fixtures;
pub mod from_core;
pub mod geometry;
pub mod legend;
pub mod lod;
pub mod pick;
mod pipelines;
mod render;
pub mod scene;
pub mod settings;
pub mod shaders;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use camera::{Camera, Preset};
pub use colormap::Colormap;
pub use legend::Legend;
pub use pick::Pick;
pub use render::{FrameStats, Image, MissionView};
pub use scene::Scene;
pub use settings::{FieldMode, TrackColour, ViewSettings};

/// What can go wrong building or drawing a view.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ViewError {
    /// No graphics adapter (no GPU, no lavapipe, no WebGL2).
    #[error("no graphics adapter: {0}")]
    NoAdapter(String),
    /// The adapter refused the device.
    #[error("the graphics device could not be created: {0}")]
    Device(String),
    /// The adapter cannot hold a texture this large.
    #[error("{what} needs a {side}-texel texture but this adapter allows {max}")]
    TooLarge {
        /// Which texture.
        what: &'static str,
        /// Texels needed per side.
        side: u32,
        /// The adapter's limit.
        max: u32,
    },
    /// A grid's geometry is not a finite, increasing lon/lat grid.
    #[error("{0} grid geometry is not finite and increasing")]
    BadGeometry(&'static str),
    /// A grid is too small or too large.
    #[error("{what} grid is {nx} × {ny}: each side must be 2 to {max} nodes")]
    GridSize {
        /// Which grid.
        what: &'static str,
        /// Nodes along x.
        nx: usize,
        /// Nodes along y.
        ny: usize,
        /// The largest side allowed.
        max: usize,
    },
    /// An array does not match its grid.
    #[error("{what} has {got} values but its grid needs {expected}")]
    Length {
        /// Which array.
        what: &'static str,
        /// Values the grid needs.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// Every value is NaN.
    #[error("{0} has no finite value")]
    NoFiniteValues(&'static str),
    /// A coordinate is NaN or off the globe.
    #[error("{0} has a NaN or out-of-range coordinate")]
    BadCoordinate(String),
    /// A colour-map name that is not one of the tables.
    #[error("unknown colour map {0:?}: use deep, topo, thermal, balance or speed")]
    UnknownColormap(String),
    /// Reading the rendered image back failed.
    #[error("reading the frame back failed: {0}")]
    Readback(String),
    /// Encoding an image failed.
    #[error("encoding the image failed: {0}")]
    Encode(String),
    /// No scene has been set.
    #[error("no scene to draw: set one first")]
    NoScene,
}
