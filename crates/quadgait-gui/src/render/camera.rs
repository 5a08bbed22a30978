//! The orbit camera: a target point, a yaw/pitch/distance around it, and whether it follows the
//! robot. Presets give the views a paper uses (side, front, top, three-quarter).

use glam::{Mat4, Vec3};

/// A named camera placement (`--camera`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraPreset {
    /// From the robot's right: it walks left to right across the frame (like Figs. 10–11's sketch).
    Side,
    /// From ahead of the robot, looking back at it.
    Front,
    /// From above.
    Top,
    /// From ahead-right and above: the view that shows all four legs.
    ThreeQuarter,
}

impl CameraPreset {
    /// Every preset.
    pub const ALL: [CameraPreset; 4] = [
        CameraPreset::Side,
        CameraPreset::Front,
        CameraPreset::Top,
        CameraPreset::ThreeQuarter,
    ];

    /// The preset's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            CameraPreset::Side => "side",
            CameraPreset::Front => "front",
            CameraPreset::Top => "top",
            CameraPreset::ThreeQuarter => "three-quarter",
        }
    }
}

impl std::str::FromStr for CameraPreset {
    type Err = quadgait_core::model::input::Malformed;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|p| p.name()).collect();
                quadgait_core::model::input::Malformed(format!(
                    "camera must be one of {}, got '{s}'",
                    names.join(", ")
                ))
            })
    }
}

/// Where the camera looks from and at. Angles in degrees; yaw is measured about +Z from +X to
/// the camera's position, so −90° puts it on the robot's right (−Y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The point looked at.
    pub target_m: Vec3,
    /// Azimuth of the camera around the target.
    pub yaw_deg: f32,
    /// Elevation above the floor's plane (−89°…89°).
    pub pitch_deg: f32,
    /// Distance from the target.
    pub distance_m: f32,
    /// Vertical field of view.
    pub fov_y_deg: f32,
    /// Keep the target on the robot's body as it moves.
    pub follow: bool,
}

/// Height above the floor the camera aims at when following: about the body's height, so the
/// robot sits mid-frame.
pub const FOLLOW_HEIGHT_M: f32 = 0.09;

impl Camera {
    /// A preset, aimed at `target_m`.
    pub fn preset(preset: CameraPreset, target_m: Vec3) -> Self {
        let (yaw_deg, pitch_deg, distance_m) = match preset {
            CameraPreset::Side => (-90.0, 8.0, 0.75),
            CameraPreset::Front => (0.0, 10.0, 0.75),
            CameraPreset::Top => (-90.0, 89.0, 0.85),
            CameraPreset::ThreeQuarter => (-40.0, 24.0, 0.75),
        };
        Camera {
            target_m,
            yaw_deg,
            pitch_deg,
            distance_m,
            fov_y_deg: 35.0,
            follow: true,
        }
    }

    /// The camera's position.
    pub fn eye_m(&self) -> Vec3 {
        let (yaw, pitch) = (self.yaw_deg.to_radians(), self.pitch_deg.to_radians());
        let dir = Vec3::new(
            pitch.cos() * yaw.cos(),
            pitch.cos() * yaw.sin(),
            pitch.sin(),
        );
        self.target_m + dir * self.distance_m
    }

    /// World → clip for a viewport of `aspect` (width / height); depth 0…1 as wgpu wants.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let eye = self.eye_m();
        // Looking straight down, +Z cannot be "up": use the heading the yaw gives.
        let up = if self.pitch_deg.abs() > 85.0 {
            let yaw = self.yaw_deg.to_radians();
            -Vec3::new(yaw.cos(), yaw.sin(), 0.0) * self.pitch_deg.signum()
        } else {
            Vec3::Z
        };
        let view = glam::camera::rh::view::look_at_mat4(eye, self.target_m, up);
        // Depth 0…1, y up: the DirectX convention, which is wgpu's.
        let proj = glam::camera::rh::proj::directx::perspective(
            self.fov_y_deg.to_radians(),
            aspect.max(1e-3),
            0.01,
            200.0,
        );
        proj * view
    }

    /// The line of sight through a point of the viewport, `ndc` in −1…1 (x right, y up): its
    /// origin (on the near plane) and unit direction, for picking what the mouse is over.
    pub fn ray_through(&self, ndc: glam::Vec2, aspect: f32) -> (Vec3, Vec3) {
        let inverse = self.view_proj(aspect).inverse();
        let near = inverse.project_point3(ndc.extend(0.0));
        let far = inverse.project_point3(ndc.extend(1.0));
        (near, (far - near).normalize_or_zero())
    }

    /// Rotates the orbit by a drag (degrees), keeping the pitch off the poles.
    pub fn orbit(&mut self, d_yaw_deg: f32, d_pitch_deg: f32) {
        self.yaw_deg = (self.yaw_deg + d_yaw_deg).rem_euclid(360.0);
        self.pitch_deg = (self.pitch_deg + d_pitch_deg).clamp(-5.0, 89.0);
    }

    /// Zooms by a factor (> 1 moves away), within 0.15–20 m.
    pub fn zoom(&mut self, factor: f32) {
        self.distance_m = (self.distance_m * factor).clamp(0.15, 20.0);
    }

    /// Aims at the robot's body if following.
    pub fn track(&mut self, body_position_m: Vec3) {
        if self.follow {
            self.target_m = Vec3::new(body_position_m.x, body_position_m.y, FOLLOW_HEIGHT_M);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre() {
        for preset in [
            CameraPreset::Side,
            CameraPreset::Front,
            CameraPreset::Top,
            CameraPreset::ThreeQuarter,
        ] {
            let cam = Camera::preset(preset, Vec3::new(1.0, 2.0, 0.1));
            let p = cam.view_proj(16.0 / 9.0).project_point3(cam.target_m);
            assert!(p.x.abs() < 1e-4 && p.y.abs() < 1e-4, "{preset:?}: {p}");
            assert!(p.z > 0.0 && p.z < 1.0, "{preset:?}: depth {p}");
        }
    }

    #[test]
    fn the_ray_through_a_pixel_passes_through_what_projects_there() {
        let cam = Camera::preset(CameraPreset::ThreeQuarter, Vec3::new(0.3, -0.1, 0.1));
        let vp = cam.view_proj(1.5);
        let point = Vec3::new(0.35, -0.05, 0.02);
        let ndc = vp.project_point3(point).truncate();
        let (origin, dir) = cam.ray_through(ndc, 1.5);
        let closest = origin + dir * (point - origin).dot(dir);
        assert!((closest - point).length() < 1e-4, "{closest} vs {point}");
    }

    #[test]
    fn side_view_shows_forward_to_the_right() {
        let cam = Camera::preset(CameraPreset::Side, Vec3::ZERO);
        let vp = cam.view_proj(1.0);
        let ahead = vp.project_point3(Vec3::new(0.1, 0.0, 0.0));
        assert!(ahead.x > 0.05, "forward should be to the right: {ahead}");
    }
}
