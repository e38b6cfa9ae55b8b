//! A perspective look-at camera and the matrices derived from it.

use glam::{Mat4, Vec3};

use crate::error::SettingsError;

/// A perspective camera looking from `eye` at `target`, with +Y up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Position of the eye, world metres.
    pub eye: Vec3,
    /// Point looked at, world metres. Must differ from `eye`.
    pub target: Vec3,
    /// Vertical field of view in degrees, in [1, 170].
    pub fov_y_deg: f32,
    /// Near clip distance in metres, in (0, far).
    pub near: f32,
    /// Far clip distance in metres; the water grid should end before it.
    pub far: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self { eye: Vec3::new(10.0, 3.2, 8.5), target: Vec3::new(0.0, 0.6, 0.0), fov_y_deg: 50.0, near: 0.1, far: 6000.0 }
    }
}

impl Camera {
    /// World-to-view matrix (right-handed, the camera looks down -Z).
    pub fn view(&self) -> Mat4 {
        let up = if (self.target - self.eye).normalize_or_zero().cross(Vec3::Y).length_squared() < 1e-8 { Vec3::Z } else { Vec3::Y };
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, up)
    }

    /// View-to-clip matrix with WebGPU's depth range [0, 1].
    pub fn projection(&self, aspect: f32) -> Mat4 {
        // WebGPU clip space: y up, depth in [0, 1], as Direct3D.
        glam::camera::rh::proj::directx::perspective(self.fov_y_deg.to_radians(), aspect, self.near, self.far)
    }

    /// The first pixel row, from the top, of an image of `size` that can show a point no higher
    /// than `height`: above the horizon's row nothing lower than the eye is seen. 0 (every row)
    /// when the eye is not above `height` or the camera looks straight down or up; the image's
    /// height when no row can. One row of slack for the rasteriser's rounding.
    pub fn first_row_below(&self, height: f32, size: (u32, u32)) -> u32 {
        let rows = size.1;
        let inv_view = self.view().inverse();
        let up = inv_view.transform_vector3(Vec3::Y);
        let forward = (self.target - self.eye).normalize_or_zero();
        if self.eye.y <= height || up.y <= 1e-6 {
            return 0;
        }
        // The eye ray through NDC y, at unit view depth, falls where forward.y + up.y * y *
        // tan < 0 (the look-at camera's right axis is horizontal): below the horizon's NDC y.
        let tan_y = (self.fov_y_deg.to_radians() * 0.5).tan();
        let horizon = -forward.y / (up.y * tan_y);
        // Row r's centre lies at NDC 1 - (2r + 1) / rows; the first centre below the horizon.
        let first = (((1.0 - horizon) * rows as f32 - 1.0) * 0.5).floor();
        (first.max(0.0) as u32).min(rows)
    }

    /// The same camera with eye and target reflected about the plane y = `height`.
    pub fn mirrored(&self, height: f32) -> Self {
        let m = |p: Vec3| Vec3::new(p.x, 2.0 * height - p.y, p.z);
        Self { eye: m(self.eye), target: m(self.target), ..*self }
    }

    /// Checks the fields: finite, distinct eye and target, sensible clip range and field of view.
    pub fn validate(&self) -> Result<(), SettingsError> {
        if !self.eye.is_finite() {
            return Err(SettingsError::new("camera.eye", self.eye, "must be three finite numbers".into()));
        }
        if !self.target.is_finite() || self.target.distance(self.eye) < 1e-4 {
            return Err(SettingsError::new("camera.target", self.target, "must be finite and differ from camera.eye".into()));
        }
        if !(self.fov_y_deg.is_finite() && (1.0..=170.0).contains(&self.fov_y_deg)) {
            return Err(SettingsError::new("camera.fov_y_deg", self.fov_y_deg, "must be in [1, 170] degrees".into()));
        }
        if !(self.near.is_finite() && self.near > 0.0) {
            return Err(SettingsError::new("camera.near", self.near, "must be finite and greater than zero".into()));
        }
        if !(self.far.is_finite() && self.far > self.near * 1.001) {
            return Err(SettingsError::new("camera.far", self.far, "must be finite and greater than camera.near".into()));
        }
        Ok(())
    }
}
