//! GPU uniform blocks. Each mirrors a WGSL struct field for field, with explicit padding to
//! WGSL's 16-byte alignment, and is built from the user-facing settings with `From`/`new`.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use crate::camera::Camera;
use crate::settings::{SkySettings, SsrSettings, SunSettings, WaterSettings, MAX_WAVES};
use crate::waves;

/// `struct Camera` in `common.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct CameraUniform {
    /// World to view.
    pub view: [[f32; 4]; 4],
    /// View to clip.
    pub proj: [[f32; 4]; 4],
    /// World to clip.
    pub view_proj: [[f32; 4]; 4],
    /// Clip to view.
    pub inv_proj: [[f32; 4]; 4],
    /// Clip to world.
    pub inv_view_proj: [[f32; 4]; 4],
    /// Eye position (xyz), w = near plane distance.
    pub eye: [f32; 4],
    /// Width, height, 1/width, 1/height of the render target, pixels.
    pub viewport: [f32; 4],
}

impl CameraUniform {
    /// Matrices of `camera` for a `width` x `height` target.
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let (w, h) = (width.max(1) as f32, height.max(1) as f32);
        let view = camera.view();
        let proj = camera.projection(w / h);
        let view_proj = proj * view;
        Self {
            view: view.to_cols_array_2d(),
            proj: proj.to_cols_array_2d(),
            view_proj: view_proj.to_cols_array_2d(),
            inv_proj: proj.inverse().to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            eye: camera.eye.extend(camera.near).to_array(),
            viewport: [w, h, 1.0 / w, 1.0 / h],
        }
    }
}

/// `struct Light` in `common.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct LightUniform {
    /// Unit vector toward the sun, w unused.
    pub sun_dir: [f32; 4],
    /// Sun colour times intensity, w unused.
    pub sun_color: [f32; 4],
    /// Ambient light, w unused.
    pub ambient: [f32; 4],
}

impl LightUniform {
    /// Light from the sun and the sky's ambient term.
    pub fn new(sun: &SunSettings, sky: &SkySettings) -> Self {
        let color = Vec3::from(sun.color) * sun.intensity;
        Self {
            sun_dir: sun.direction().extend(0.0).to_array(),
            sun_color: color.extend(0.0).to_array(),
            ambient: crate::sky::ambient(sky).extend(0.0).to_array(),
        }
    }
}

/// `struct Wave` in `gerstner.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
pub struct WaveUniform {
    /// Direction x, direction z, amplitude, wave number k.
    pub dir_amp_k: [f32; 4],
    /// Angular frequency ω, steepness factor Q, padding.
    pub omega_q: [f32; 4],
}

/// `struct Water` in `gerstner.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct WaterUniform {
    /// The live (non-flat) waves; the rest are zero.
    pub waves: [WaveUniform; MAX_WAVES],
    /// How many of `waves` are live.
    pub wave_count: u32,
    /// Seconds of animation.
    pub time: f32,
    /// Weight of the reflected colour.
    pub reflectivity: f32,
    /// Blinn-Phong exponent m.
    pub shininess: f32,
    /// Body colour (rgb) and diffuse coefficient k_d (a).
    pub color_diffuse: [f32; 4],
    /// Specular colour M_S (rgb) and coefficient k_S (a).
    pub specular: [f32; 4],
}

impl WaterUniform {
    /// The water at `time` seconds.
    pub fn new(water: &WaterSettings, time: f32) -> Self {
        let mut waves = [WaveUniform::default(); MAX_WAVES];
        let terms = waves::wave_terms(&water.waves);
        for (slot, t) in waves.iter_mut().zip(&terms) {
            *slot = WaveUniform { dir_amp_k: [t.dir.x, t.dir.y, t.amplitude, t.k], omega_q: [t.omega, t.q, 0.0, 0.0] };
        }
        Self {
            waves,
            wave_count: terms.len().min(MAX_WAVES) as u32,
            time,
            reflectivity: water.reflectivity,
            shininess: water.shininess,
            color_diffuse: Vec3::from(water.color).extend(water.diffuse).to_array(),
            specular: Vec3::from(water.specular_color).extend(water.specular).to_array(),
        }
    }
}

/// Bit of [`SsrUniform::flags`]: tracing is on.
pub const SSR_ENABLED: u32 = 1;
/// Bit of [`SsrUniform::flags`]: binary refinement is on.
pub const SSR_REFINE: u32 = 2;

/// `struct Ssr` in `water.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SsrUniform {
    /// Linear march iterations.
    pub max_steps: u32,
    /// Binary refinement iterations (0 when refinement is off).
    pub refine_steps: u32,
    /// [`SSR_ENABLED`] | [`SSR_REFINE`].
    pub flags: u32,
    /// Padding to 16 bytes.
    pub _pad0: u32,
    /// Step length, view-space metres.
    pub step_size: f32,
    /// Hit threshold δ, metres.
    pub bias: f32,
    /// Refinement threshold, metres.
    pub refine_bias: f32,
    /// Padding to 16 bytes.
    pub _pad1: f32,
}

impl From<&SsrSettings> for SsrUniform {
    fn from(s: &SsrSettings) -> Self {
        let flags = if s.enabled { SSR_ENABLED } else { 0 } | if s.refine { SSR_REFINE } else { 0 };
        Self {
            max_steps: s.max_steps,
            refine_steps: if s.refine { s.refine_steps } else { 0 },
            flags,
            _pad0: 0,
            step_size: s.step_size,
            bias: s.bias,
            refine_bias: s.refine_bias,
            _pad1: 0.0,
        }
    }
}

/// `struct Boat` in `boat.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct BoatUniform {
    /// Object to world.
    pub model: [[f32; 4]; 4],
    /// Object to world for normals (inverse transpose of `model`).
    pub normal_model: [[f32; 4]; 4],
    /// Applied to world positions before projection only: identity, or the reflection about
    /// the water plane when drawing the planar-mirror ground truth.
    pub mirror: [[f32; 4]; 4],
    /// Eye position used for the specular term (the mirrored eye for mirror images), w unused.
    pub lighting_eye: [f32; 4],
    /// k_S, shininess, 1 for a mirror image (else 0), mirror plane height.
    pub material: [f32; 4],
}

impl BoatUniform {
    /// The boat at `model`, lit for `camera`; `mirror_plane = Some(h)` draws its reflection
    /// about the plane y = h instead.
    pub fn new(model: Mat4, camera: &Camera, material: &crate::scene::BoatMaterial, mirror_plane: Option<f32>) -> Self {
        let (mirror, eye) = match mirror_plane {
            Some(h) => (
                Mat4::from_translation(Vec3::Y * h) * Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)) * Mat4::from_translation(-Vec3::Y * h),
                camera.mirrored(h).eye,
            ),
            None => (Mat4::IDENTITY, camera.eye),
        };
        Self {
            model: model.to_cols_array_2d(),
            normal_model: model.inverse().transpose().to_cols_array_2d(),
            mirror: mirror.to_cols_array_2d(),
            lighting_eye: eye.extend(1.0).to_array(),
            material: [material.specular, material.shininess, f32::from(u8::from(mirror_plane.is_some())), mirror_plane.unwrap_or(0.0)],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_sizes_match_wgsl_layouts() {
        assert_eq!(std::mem::size_of::<CameraUniform>(), 5 * 64 + 32);
        assert_eq!(std::mem::size_of::<LightUniform>(), 48);
        assert_eq!(std::mem::size_of::<WaterUniform>(), MAX_WAVES * 32 + 48);
        assert_eq!(std::mem::size_of::<SsrUniform>(), 32);
        assert_eq!(std::mem::size_of::<BoatUniform>(), 3 * 64 + 32);
    }

    #[test]
    fn ssr_settings_reach_the_uniform() {
        let s = SsrSettings { max_steps: 77, step_size: 0.3, bias: 0.2, refine: false, refine_steps: 5, refine_bias: 0.05, enabled: true };
        let u = SsrUniform::from(&s);
        assert_eq!((u.max_steps, u.refine_steps, u.flags), (77, 0, SSR_ENABLED));
        assert_eq!((u.step_size, u.bias, u.refine_bias), (0.3, 0.2, 0.05));
        let u = SsrUniform::from(&SsrSettings { refine: true, enabled: false, ..s });
        assert_eq!((u.refine_steps, u.flags), (5, SSR_REFINE));
    }
}
