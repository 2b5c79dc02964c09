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

/// The preset views.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// Straight down, north up.
    Top,
    /// From the south-west, 35° down.
    Oblique,
    /// Behind the start of the track, looking along its first quarter, 20° down.
    AlongTrack,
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

    /// Moves to a preset. `track` is the track's start and the point a quarter along it (world
    /// metres) for [`Preset::AlongTrack`]; without them that preset looks north.
    pub fn preset(&mut self, preset: Preset, framing: Camera, track: Option<[Vec3; 2]>) {
        *self = framing;
        match preset {
            Preset::Top => {
                self.heading_rad = 0.0;
                self.elevation_rad = std::f32::consts::FRAC_PI_2 - 1e-3;
            }
            Preset::Oblique => {}
            Preset::AlongTrack => {
                let (from, to) = track.map_or((framing.target, framing.target + Vec3::Y), |[a, b]| (a, b));
                let dir = (to - from).truncate();
                self.heading_rad = if dir.length() > 0.0 { dir.x.atan2(dir.y) } else { 0.0 };
                self.elevation_rad = 0.35;
                // Frame the stretch from→to from behind its start.
                self.target = (from + to) * 0.5;
                self.distance_m = ((to - from).length() * 1.1).max(2_000.0);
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
    fn orbit_zoom_and_presets_stay_in_range() {
        let framing = Camera::framing(Vec3::ZERO, [1_000.0, 1_000.0]);
        let mut c = framing;
        c.orbit(10.0, 10.0);
        assert!(c.elevation_rad < std::f32::consts::FRAC_PI_2 && c.heading_rad < std::f32::consts::TAU);
        c.zoom(1e12);
        assert_eq!(c.distance_m, 1.0);
        c.zoom(f32::NAN);
        assert_eq!(c.distance_m, 1.0);
        c.preset(
            Preset::AlongTrack,
            framing,
            Some([Vec3::ZERO, Vec3::new(100.0, 0.0, 0.0)]),
        );
        assert!(
            (c.heading_rad - std::f32::consts::FRAC_PI_2).abs() < 1e-6,
            "looks east along an eastward leg"
        );
        c.preset(Preset::Top, framing, None);
        assert!(c.forward().z < -0.99);
    }
}
