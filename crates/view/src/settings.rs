//! Display settings: exaggeration, colours, contours, which layers show, the playback time.
//! None of this reaches the science: it is not part of an experiment spec, an episode or
//! an artifact, and changing it changes no fingerprint (tests/tests/view.rs checks that).

use crate::colormap::Colormap;

/// How a science field is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldMode {
    /// Not shown.
    Off,
    /// Draped on the seabed surface.
    Drape,
    /// A horizontal slice at the field's depth.
    Slice,
}

/// What colours the executed track.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrackColour {
    /// Depth (cmocean deep).
    Depth,
    /// Time since the epoch (cmocean thermal).
    Time,
    /// One colour per run, for comparing runs.
    Run,
}

/// Everything the user can change about how the view looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewSettings {
    /// Vertical exaggeration, 1 to 500.
    pub exaggeration: f32,
    /// Colour table of the seabed.
    pub terrain_colormap: Colormap,
    /// Hillshade lighting on the seabed.
    pub hillshade: bool,
    /// Isobath spacing, metres; 0 hides the isobaths.
    pub contour_interval_m: f32,
    /// How the field shows.
    pub field_mode: FieldMode,
    /// Colour table of the field.
    pub field_colormap: Colormap,
    /// Current vectors shown.
    pub show_currents: bool,
    /// Plans (legs, waypoints, acceptance circles) shown.
    pub show_plan: bool,
    /// Observations shown, as dots coloured by value. Off by default: a glider observes
    /// every few hundred metres, so at a mission's scale the dots cover the track.
    pub show_observations: bool,
    /// The curtain shown.
    pub show_curtain: bool,
    /// What colours the track. By run by default: one strong colour per run reads against
    /// any seabed and tells runs apart, and seen from above a dive's colour by depth is
    /// mostly its shallow top.
    pub track_colour: TrackColour,
    /// Playback time, seconds since the epoch: tracks are drawn up to it. None draws all.
    pub time_s: Option<f64>,
    /// Width of the thin lines (plan legs, acceptance circles, current vectors), pixels.
    pub line_width_px: f32,
    /// Width of the executed track's ribbon, pixels, not counting its dark edges (1.5 px
    /// each side): wide enough to read at any zoom against any seabed colour.
    pub track_width_px: f32,
    /// Draws the colour ramps (with tick marks) and the scale bar into the frame, for
    /// native figures. The page turns it off and draws them, with their numbers, in HTML.
    pub frame_legend: bool,
}

impl Default for ViewSettings {
    fn default() -> Self {
        ViewSettings {
            exaggeration: 10.0,
            terrain_colormap: Colormap::Deep,
            hillshade: true,
            contour_interval_m: 200.0,
            field_mode: FieldMode::Off,
            field_colormap: Colormap::Thermal,
            show_currents: true,
            show_plan: true,
            show_observations: false,
            show_curtain: true,
            track_colour: TrackColour::Run,
            time_s: None,
            line_width_px: 2.5,
            track_width_px: 5.0,
            frame_legend: true,
        }
    }
}

impl ViewSettings {
    /// The settings with every value brought into range (NaN becomes the default).
    ///
    /// ```
    /// let s = glider_view::ViewSettings { exaggeration: f32::NAN, line_width_px: 1e6, track_width_px: 0.0, ..Default::default() };
    /// let s = s.sanitised();
    /// assert_eq!((s.exaggeration, s.line_width_px, s.track_width_px), (10.0, 16.0, 1.0));
    /// ```
    pub fn sanitised(mut self) -> Self {
        let d = ViewSettings::default();
        let fix = |v: f32, lo: f32, hi: f32, default: f32| if v.is_finite() { v.clamp(lo, hi) } else { default };
        self.exaggeration = fix(self.exaggeration, 1.0, 500.0, d.exaggeration);
        self.contour_interval_m = fix(self.contour_interval_m, 0.0, 10_000.0, d.contour_interval_m);
        self.line_width_px = fix(self.line_width_px, 0.5, 16.0, d.line_width_px);
        self.track_width_px = fix(self.track_width_px, 1.0, 24.0, d.track_width_px);
        self.time_s = self.time_s.filter(|t| t.is_finite());
        self
    }
}
