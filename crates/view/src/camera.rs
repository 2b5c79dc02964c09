//! The orbit camera: a target point, a heading (clockwise from north, like the core's
//! headings), an elevation angle above the horizon and a distance; preset views; the
//! projection, frustum planes for culling, and the ray under a pixel for picking.
//!
//! World frame (see [`crate::scene::LocalFrame`]): x east, y north, z up, metres; the
//! vertical exaggeration is applied to z before anything reaches the camera.

use glam::{Mat4, Vec3, Vec4};

/// Vertical field of view, radians.
pub const FOV_Y_RAD: f32 = 0.7;

/// An orbit camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The point looked at, world metres.
    pub target: Vec3,
    /// Direction the camera looks, clockwise from north, radians.
    pub heading_rad: f32,
    /// Angle of the view ray below the horizon, radians (π/2 looks straight down).
    pub elevation_rad: f32,
    /// Distance from the target, metres.
    pub distance_m: f32,
}

/// The preset views. Each frames what it names from the scene, at the frame's aspect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// The default: the missions (plans and tracks, with the seabed around them) from
    /// 45° up, looking across the first track so it runs left (deployment) to right.
    /// Without a run, the whole terrain from the south.
    Mission,
    /// Plan view: straight down on the whole terrain, north up, like the map.
    Top,
    /// The whole terrain from the south-west, 35° down.
    Oblique,
    /// Side view of the first track's section, 5° down, with the seabed between the eye
    /// and the track cut away: the dives against the seabed under them, deployment on the
    /// left.
    Side,
    /// Behind the start of the track, looking along its first quarter, 20° down.
    AlongTrack,
}

impl Preset {
    /// Every preset, in the order the page offers them.
    pub const ALL: [Preset; 5] = [
        Preset::Mission,
        Preset::Top,
        Preset::Oblique,
        Preset::Side,
        Preset::AlongTrack,
    ];

    /// The short name the page and the command line use.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Mission => "mission",
            Preset::Top => "top",
            Preset::Oblique => "oblique",
            Preset::Side => "side",
            Preset::AlongTrack => "along",
        }
    }

    /// The preset named `name` ("reset" is the default, [`Preset::Mission`]).
    ///
    /// ```
    /// use glider_view::Preset;
    /// assert_eq!(Preset::from_name("side"), Some(Preset::Side));
    /// assert_eq!(Preset::from_name("reset"), Some(Preset::Mission));
    /// assert!(Preset::ALL.iter().all(|p| Preset::from_name(p.name()) == Some(*p)));
    /// ```
    pub fn from_name(name: &str) -> Option<Preset> {
        match name {
            "reset" => Some(Preset::Mission),
            _ => Preset::ALL.into_iter().find(|p| p.name() == name),
        }
    }

    /// (heading, elevation) in radians; the section's heading for the views across it.
    fn angles(self, across: Option<f32>) -> (f32, f32) {
        match self {
            Preset::Mission => (across.unwrap_or(0.0), 45f32.to_radians()),
            Preset::Top => (0.0, std::f32::consts::FRAC_PI_2 - 1e-3),
            Preset::Oblique => (45f32.to_radians(), 35f32.to_radians()),
            Preset::Side => (across.unwrap_or(0.0), 5f32.to_radians()),
            Preset::AlongTrack => (0.0, 20f32.to_radians()),
        }
    }
}

/// What the presets frame, world metres with the exaggeration applied to z.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Framing {
    /// Corners of the terrain's box, from the deepest seabed to the highest land.
    pub terrain: Vec<Vec3>,
    /// The missions and the seabed around them (empty without a run or plan).
    pub mission: Vec<Vec3>,
    /// The first track and the seabed under it (empty without a track).
    pub section: Vec<Vec3>,
    /// The first track's start and end (its deployment and recovery ends).
    pub ends: Option<[Vec3; 2]>,
    /// The first track's start and the point a quarter along it.
    pub first_quarter: Option<[Vec3; 2]>,
}

/// The heading that looks across the line `from → to` with `from` on the left of the
/// screen: the camera's right (cos h, −sin h) points along the line.
fn across(from: Vec3, to: Vec3) -> Option<f32> {
    let d = (to - from).truncate();
    (d.length() > 1.0).then(|| (-d.y).atan2(d.x))
}

impl Camera {
    /// The oblique view that frames a box of `half_extent_m` (x, y) around `centre`.
    pub fn framing(centre: Vec3, half_extent_m: [f32; 2]) -> Self {
        let radius = half_extent_m[0].hypot(half_extent_m[1]).max(1.0);
        Camera {
            target: centre,
            heading_rad: 0.6,
            elevation_rad: 0.62,
            distance_m: radius / (FOV_Y_RAD / 2.0).tan() * 1.05,
        }
    }

    /// The camera at `heading` and `elevation` that sees every point of `points` within
    /// 90% of the frame of `aspect` (width / height), looking at their box's centre.
    pub fn fit(heading_rad: f32, elevation_rad: f32, points: &[Vec3], aspect: f32) -> Self {
        let (lo, hi) = points.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let target = if points.is_empty() { Vec3::ZERO } else { (lo + hi) * 0.5 };
        let mut c = Camera {
            target,
            heading_rad,
            elevation_rad,
            distance_m: 1.0,
        };
        let (f, (sh, ch)) = (c.forward(), heading_rad.sin_cos());
        let right = Vec3::new(ch, -sh, 0.0);
        let up = right.cross(f);
        let t = (FOV_Y_RAD / 2.0).tan() * 0.9;
        // A point `s` beyond the target along the view is seen from D + s: it fits when
        // its offsets across the view are within (D + s) × t (× aspect sideways).
        let distance = points.iter().fold(1.0f32, |d, p| {
            let q = *p - target;
            let s = q.dot(f);
            let need = (q.dot(up).abs() / t).max(q.dot(right).abs() / (t * aspect.max(1e-3))) - s;
            d.max(need).max(1.0 - s * 1.05)
        });
        c.distance_m = distance.clamp(1.0, 1e7);
        c
    }

    /// The side view's cut: (nx, ny, d) with the seabed where x·nx + y·ny + d > 0 hidden,
    /// a vertical plane along the section just on the eye's side of every point of it, so
    /// the seabed in front of the track does not hide it. None without a section.
    pub fn section_cut(framing: &Framing) -> Option<[f32; 3]> {
        let [a, b] = framing.ends?;
        let h = across(a, b)?;
        // Toward the eye, which looks along (sin h, cos h).
        let n = -glam::Vec2::new(h.sin(), h.cos());
        let reach = framing
            .section
            .iter()
            .map(|q| n.dot(q.truncate() - a.truncate()))
            .fold(0.0f32, f32::max);
        let margin = 100.0 + 0.01 * (b - a).truncate().length();
        Some([n.x, n.y, -n.dot(a.truncate()) - reach - margin])
    }

    /// The camera of `preset` for `framing` at `aspect` (width / height).
    pub fn for_preset(preset: Preset, framing: &Framing, aspect: f32) -> Self {
        let across = framing.ends.and_then(|[a, b]| across(a, b));
        let (heading, elevation) = preset.angles(across);
        let or_terrain = |v: &Vec<Vec3>| {
            if v.is_empty() {
                framing.terrain.clone()
            } else {
                v.clone()
            }
        };
        match preset {
            Preset::Mission => Camera::fit(heading, elevation, &or_terrain(&framing.mission), aspect),
            Preset::Top | Preset::Oblique => Camera::fit(heading, elevation, &framing.terrain, aspect),
            Preset::Side => Camera::fit(heading, elevation, &or_terrain(&framing.section), aspect),
            Preset::AlongTrack => {
                let centre = Camera::fit(heading, elevation, &framing.terrain, aspect).target;
                let [from, to] = framing.first_quarter.unwrap_or([centre, centre + Vec3::Y]);
                let dir = (to - from).truncate();
                Camera {
                    heading_rad: if dir.length() > 0.0 { dir.x.atan2(dir.y) } else { 0.0 },
                    elevation_rad: elevation,
                    // Frame the stretch from→to from behind its start.
                    target: (from + to) * 0.5,
                    distance_m: ((to - from).length() * 1.1).max(2_000.0),
                }
            }
        }
    }

    /// Unit vector from the eye toward the target.
    pub fn forward(&self) -> Vec3 {
        let (sh, ch) = self.heading_rad.sin_cos();
        let (se, ce) = self.elevation_rad.sin_cos();
        Vec3::new(sh * ce, ch * ce, -se)
    }

    /// Eye position, world metres.
    pub fn eye(&self) -> Vec3 {
        self.target - self.forward() * self.distance_m
    }

    /// Turns by `d_heading_rad` and tilts by `d_elevation_rad` (kept between 2° and 90°).
    pub fn orbit(&mut self, d_heading_rad: f32, d_elevation_rad: f32) {
        self.heading_rad = (self.heading_rad + d_heading_rad).rem_euclid(std::f32::consts::TAU);
        self.elevation_rad = (self.elevation_rad + d_elevation_rad).clamp(0.035, std::f32::consts::FRAC_PI_2 - 1e-3);
    }

    /// Moves the target by a fraction of the view in screen directions (right, up).
    pub fn pan(&mut self, right_frac: f32, up_frac: f32) {
        let (sh, ch) = self.heading_rad.sin_cos();
        let right = Vec3::new(ch, -sh, 0.0);
        let ahead = Vec3::new(sh, ch, 0.0);
        let scale = self.distance_m * (FOV_Y_RAD / 2.0).tan() * 2.0;
        self.target += (right * right_frac + ahead * up_frac) * scale;
    }

    /// Zooms by `factor` (> 1 moves closer), within 1 m and 10,000 km.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m = (self.distance_m / factor).clamp(1.0, 1e7);
        }
    }

    /// The view-projection matrix for an aspect ratio (width / height).
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let eye = self.eye();
        let up = if self.elevation_rad > 1.5 {
            Vec3::new(self.heading_rad.sin(), self.heading_rad.cos(), 0.0)
        } else {
            Vec3::Z
        };
        let view = Mat4::look_at_rh(eye, self.target, up);
        let near = (self.distance_m * 0.002).max(0.5);
        let proj = Mat4::perspective_rh(FOV_Y_RAD, aspect.max(1e-3), near, self.distance_m * 20.0 + 1.0);
        proj * view
    }

    /// Frustum planes (a, b, c, d), inside where a·x + b·y + c·z + d ≥ 0 (WebGPU clip z in [0, 1]).
    pub fn frustum(&self, aspect: f32) -> [[f32; 4]; 6] {
        let m = self.view_proj(aspect);
        let (r0, r1, r2, r3) = (m.row(0), m.row(1), m.row(2), m.row(3));
        let planes: [Vec4; 6] = [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2];
        planes.map(|p| {
            let n = p.truncate().length().max(1e-20);
            (p / n).to_array()
        })
    }

    /// The ray (origin, unit direction) under pixel (px, py) of a `width × height` view.
    pub fn ray(&self, px: f32, py: f32, width: f32, height: f32) -> (Vec3, Vec3) {
        let inv = self.view_proj(width / height).inverse();
        let ndc_x = px / width * 2.0 - 1.0;
        let ndc_y = 1.0 - py / height * 2.0;
        let near = inv.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = inv.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        (near, (far - near).normalize_or_zero())
    }

    /// Pixel position of a world point, or None behind the camera.
    pub fn to_pixel(&self, p: Vec3, width: f32, height: f32) -> Option<[f32; 2]> {
        let clip = self.view_proj(width / height) * p.extend(1.0);
        (clip.w > 1e-6).then(|| {
            [
                (clip.x / clip.w + 1.0) * 0.5 * width,
                (1.0 - clip.y / clip.w) * 0.5 * height,
            ]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_is_clockwise_from_north() {
        let mut c = Camera {
            target: Vec3::ZERO,
            heading_rad: 0.0,
            elevation_rad: 0.3,
            distance_m: 100.0,
        };
        assert!(
            c.forward().y > 0.9 && c.eye().y < 0.0,
            "heading 0 looks north from the south"
        );
        c.heading_rad = std::f32::consts::FRAC_PI_2;
        assert!(c.forward().x > 0.9, "heading π/2 looks east");
        assert!(c.eye().z > 0.0, "the eye is above the target");
    }

    #[test]
    fn the_target_projects_to_the_centre_and_its_ray_comes_back() {
        let c = Camera::framing(Vec3::new(500.0, -200.0, -50.0), [10_000.0, 8_000.0]);
        let [px, py] = c.to_pixel(c.target, 800.0, 600.0).unwrap();
        assert!((px - 400.0).abs() < 0.01 && (py - 300.0).abs() < 0.01);
        let (o, d) = c.ray(400.0, 300.0, 800.0, 600.0);
        let along = (c.target - o).dot(d);
        assert!((o + d * along - c.target).length() < 0.5);
        assert!(c.frustum(800.0 / 600.0).iter().all(|p| p[0] * c.target.x
            + p[1] * c.target.y
            + p[2] * c.target.z
            + p[3]
            > 0.0));
    }

    #[test]
    fn orbit_and_zoom_stay_in_range() {
        let mut c = Camera::framing(Vec3::ZERO, [1_000.0, 1_000.0]);
        c.orbit(10.0, 10.0);
        assert!(c.elevation_rad < std::f32::consts::FRAC_PI_2 && c.heading_rad < std::f32::consts::TAU);
        c.zoom(1e12);
        assert_eq!(c.distance_m, 1.0);
        c.zoom(f32::NAN);
        assert_eq!(c.distance_m, 1.0);
    }

    /// A 100 × 60 km terrain 2 km deep (× 10) and a track east along y = −10 km.
    fn framing() -> Framing {
        let box_corners = |x: f32, y: f32, z0: f32, z1: f32| {
            let mut v = Vec::new();
            for (sx, sy, z) in [(-1.0, -1.0, z0), (1.0, -1.0, z0), (-1.0, 1.0, z0), (1.0, 1.0, z0)] {
                v.push(Vec3::new(sx * x, sy * y, z));
                v.push(Vec3::new(sx * x, sy * y, z1));
            }
            v
        };
        let (a, b) = (
            Vec3::new(-20_000.0, -10_000.0, 0.0),
            Vec3::new(20_000.0, -10_000.0, -1_000.0),
        );
        Framing {
            terrain: box_corners(50_000.0, 30_000.0, 0.0, -20_000.0),
            mission: vec![
                a,
                b,
                a - Vec3::new(5_000.0, 5_000.0, 3_000.0),
                b + Vec3::new(5_000.0, 5_000.0, 0.0),
            ],
            section: vec![a, b, Vec3::new(0.0, -10_000.0, -4_000.0)],
            ends: Some([a, b]),
            first_quarter: Some([a, (a * 3.0 + b) / 4.0]),
        }
    }

    #[test]
    fn every_preset_sees_what_it_frames() {
        let f = framing();
        let aspect = 4.0 / 3.0;
        for preset in Preset::ALL {
            let c = Camera::for_preset(preset, &f, aspect);
            let points = match preset {
                Preset::Mission => &f.mission,
                Preset::Side => &f.section,
                Preset::Top | Preset::Oblique => &f.terrain,
                Preset::AlongTrack => continue,
            };
            for p in points {
                let [x, y] = c.to_pixel(*p, 800.0, 600.0).expect("in front of the eye");
                assert!(
                    (0.0..=800.0).contains(&x) && (0.0..=600.0).contains(&y),
                    "{preset:?}: {p} at pixel ({x}, {y})"
                );
            }
            // Fitted, not far: some point reaches the outer 20% of the frame.
            let edge = points
                .iter()
                .filter_map(|p| c.to_pixel(*p, 800.0, 600.0))
                .map(|[x, y]| ((x - 400.0) / 400.0).abs().max(((y - 300.0) / 300.0).abs()))
                .fold(0.0f32, f32::max);
            assert!(edge > 0.8, "{preset:?} frames loosely: {edge}");
        }
    }

    #[test]
    fn presets_look_the_way_their_names_say() {
        let f = framing();
        let at = |p| Camera::for_preset(p, &f, 4.0 / 3.0);
        assert!(at(Preset::Top).forward().z < -0.99, "plan view looks straight down");
        let oblique = at(Preset::Oblique);
        assert!(
            (oblique.heading_rad - std::f32::consts::FRAC_PI_4).abs() < 1e-6,
            "from the south-west"
        );
        assert!((oblique.elevation_rad.to_degrees() - 35.0).abs() < 1e-3);
        // The track runs east: the views across it look north with the start on the left.
        let (mission, side) = (at(Preset::Mission), at(Preset::Side));
        assert!(mission.heading_rad.abs() < 1e-6 && side.heading_rad.abs() < 1e-6);
        let [ax, _] = side.to_pixel(f.ends.unwrap()[0], 800.0, 600.0).unwrap();
        let [bx, _] = side.to_pixel(f.ends.unwrap()[1], 800.0, 600.0).unwrap();
        assert!(ax < bx, "deployment on the left");
        assert!(side.elevation_rad < 0.2 && mission.elevation_rad > 0.7);
        // The cut hides the seabed on the eye's side of the section, not the section.
        let [nx, ny, d] = Camera::section_cut(&f).expect("a section");
        let cut = |p: Vec3| p.x * nx + p.y * ny + d > 0.0;
        assert!(cut(side.eye()) && f.section.iter().all(|p| !cut(*p)));
        assert!(
            !cut(Vec3::new(0.0, 20_000.0, -5_000.0)),
            "the seabed behind the track stays"
        );
        assert!(
            mission.distance_m < oblique.distance_m,
            "the mission view is framed on the mission"
        );
        let along = at(Preset::AlongTrack);
        assert!(
            (along.heading_rad - std::f32::consts::FRAC_PI_2).abs() < 1e-6,
            "looks east along an eastward leg"
        );
        assert_ne!(
            at(Preset::Mission),
            at(Preset::Oblique),
            "the default is not the oblique view"
        );
        assert_eq!(
            across(Vec3::ZERO, Vec3::new(0.0, -1000.0, 0.0)),
            Some(std::f32::consts::FRAC_PI_2),
            "a southward track is seen from the west"
        );
    }
}
