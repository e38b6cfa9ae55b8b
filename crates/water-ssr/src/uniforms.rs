//! GPU uniform blocks. Each mirrors a WGSL struct field for field, with explicit padding to
//! WGSL's 16-byte alignment, and is built from the user-facing settings with `From`/`new`.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use crate::camera::Camera;
#[cfg(test)]
use crate::settings::HitValidation;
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
        let proj = camera.projection(width.max(1) as f32 / height.max(1) as f32);
        Self::with_projection(camera, proj, width, height)
    }

    /// `camera`'s view with another projection `proj` (the planar probe's widened frustum).
    pub fn with_projection(camera: &Camera, proj: Mat4, width: u32, height: u32) -> Self {
        let (w, h) = (width.max(1) as f32, height.max(1) as f32);
        let view = camera.view();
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
    /// x: 1 for Schlick's Fresnel (else the constant reflectivity), y: F0; zw padding.
    pub fresnel: [f32; 4],
    /// Body colour (rgb) and diffuse coefficient k_d (a).
    pub color_diffuse: [f32; 4],
    /// Specular colour M_S (rgb) and coefficient k_S (a).
    pub specular: [f32; 4],
    /// How the shading reads the hits: x, y: the scene's Blinn-Phong k_S and m; z: 1 to see
    /// each hit from the water point (`SsrSettings::reshade`); w: 1 when the trace runs (the
    /// planar probe then answers only what the screen cannot). Set by [`Self::with_hits`].
    pub hits: [f32; 4],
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
            fresnel: [f32::from(u8::from(water.fresnel)), water.fresnel_f0, 0.0, 0.0],
            color_diffuse: Vec3::from(water.color).extend(water.diffuse).to_array(),
            specular: Vec3::from(water.specular_color).extend(water.specular).to_array(),
            hits: [0.0; 4],
        }
    }

    /// With the hits read as `ssr` says, `material` being the scene's Blinn-Phong specular
    /// (`None`: unknown, the hits keep the camera's colour).
    pub fn with_hits(self, ssr: &SsrSettings, material: Option<&crate::scene::BoatMaterial>) -> Self {
        let reshade = ssr.reshade && material.is_some();
        let material = material.copied().unwrap_or_default();
        let flag = |on: bool| f32::from(u8::from(on));
        Self { hits: [material.specular, material.shininess, flag(reshade), flag(ssr.enabled)], ..self }
    }
}

/// Bits of [`SsrUniform::flags`]. The WGSL constants of the same names are generated from
/// these ([`crate::shaders::ssr_constants`]), so the two cannot drift apart.
pub mod ssr_flags {
    /// Tracing is on.
    pub const ENABLED: u32 = 1;
    /// The linear march's binary refinement is on.
    pub const REFINE: u32 = 2;
    /// Off-screen samples are refused (else clamped to the edge).
    pub const REJECT_OFFSCREEN: u32 = 4;
    /// Hits on the background are refused.
    pub const REJECT_BACKGROUND: u32 = 8;
    /// Hits on back faces are refused.
    pub const REJECT_BACKFACES: u32 = 16;
    /// Hits are weighed by the thickness confidence.
    pub const CONFIDENCE: u32 = 32;
    /// Candidate hits are checked against the scene's triangles.
    pub const EXACT: u32 = 64;
    /// Every flag, with its WGSL name.
    pub const ALL: [(&str, u32); 7] = [
        ("SSR_ENABLED", ENABLED),
        ("SSR_REFINE", REFINE),
        ("SSR_REJECT_OFFSCREEN", REJECT_OFFSCREEN),
        ("SSR_REJECT_BACKGROUND", REJECT_BACKGROUND),
        ("SSR_REJECT_BACKFACES", REJECT_BACKFACES),
        ("SSR_CONFIDENCE", CONFIDENCE),
        ("SSR_EXACT", EXACT),
    ];
}

/// `struct Ssr` in `ssr/common.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SsrUniform {
    /// Linear march iterations.
    pub max_steps: u32,
    /// Binary refinement iterations (0 when refinement is off).
    pub refine_steps: u32,
    /// [`ssr_flags`] bits.
    pub flags: u32,
    /// DDA stride in pixels.
    pub stride: u32,
    /// Linear step length, view-space metres.
    pub step_size: f32,
    /// Linear hit threshold δ, metres.
    pub bias: f32,
    /// Linear refinement threshold, metres.
    pub refine_bias: f32,
    /// Surface thickness, metres.
    pub thickness: f32,
    /// DDA and Hi-Z iteration cap.
    pub max_iterations: u32,
    /// Hi-Z single-texel steps before the traversal.
    pub hiz_start_steps: u32,
    /// Mip levels of the depth pyramid (set per frame by the trace pass).
    pub pyramid_levels: u32,
    /// DDA start jitter, fraction of the stride.
    pub jitter: f32,
    /// Edge fade width, fraction of the screen.
    pub edge_fade: f32,
    /// Distance fade end, metres (0 = off).
    pub distance_fade: f32,
    /// View-space z of the ray where the toward-camera fade starts (1 = off).
    pub camera_fade: f32,
    /// The farthest view depth, metres, of anything the scene's depth may hold, its hidden
    /// parts included (set per frame by the trace pass from [`crate::passes::WaterFrame::scene_far`];
    /// 0 = unknown). The trace resolution is the pipeline's entry point.
    pub scene_far: f32,
}

impl From<&SsrSettings> for SsrUniform {
    fn from(s: &SsrSettings) -> Self {
        let v = &s.validation;
        let bit = |on: bool, b: u32| if on { b } else { 0 };
        let flags = bit(s.enabled, ssr_flags::ENABLED)
            | bit(s.refine, ssr_flags::REFINE)
            | bit(v.offscreen, ssr_flags::REJECT_OFFSCREEN)
            | bit(v.background, ssr_flags::REJECT_BACKGROUND)
            | bit(v.backfaces, ssr_flags::REJECT_BACKFACES)
            | bit(v.confidence, ssr_flags::CONFIDENCE)
            | bit(v.exact, ssr_flags::EXACT);
        Self {
            max_steps: s.max_steps,
            refine_steps: if s.refine { s.refine_steps } else { 0 },
            flags,
            stride: s.stride,
            step_size: s.step_size,
            bias: s.bias,
            refine_bias: s.refine_bias,
            thickness: s.thickness,
            max_iterations: s.max_iterations,
            hiz_start_steps: s.hiz_start_steps,
            pyramid_levels: 1,
            jitter: s.jitter,
            edge_fade: v.edge_fade,
            distance_fade: v.distance_fade,
            camera_fade: v.camera_fade,
            scene_far: 0.0,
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
    /// k_S, shininess, 1 for a mirror image (else 0), the height below which a mirror image
    /// is cut (the mirror plane, unless [`Self::cut_below`] lowers it).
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

    /// A mirror image cut below `height` instead of below its mirror plane.
    pub fn cut_below(mut self, height: f32) -> Self {
        self.material[3] = height;
        self
    }
}

/// `struct Probe` in `planar.wgsl`: how the water shading reads the planar probe.
/// [`Zeroable::zeroed`] is the probe switched off.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ProbeUniform {
    /// World to the probe's clip space.
    pub view_proj: [[f32; 4]; 4],
    /// The probe's clip space to world.
    pub inv_view_proj: [[f32; 4]; 4],
    /// The mirrored boat's world bounding box minimum; w: 1 when the probe is on.
    pub box_min: [f32; 4],
    /// The box's maximum; w: march steps.
    pub box_max: [f32; 4],
    /// x: lookup code; y: thickness, metres; z, w: the projection's `a`, `b` (the view
    /// distance of NDC depth `z` is `b / (z + a)`).
    pub params: [f32; 4],
    /// The probe's UV rectangle that holds this frame's image (min u, min v, max u, max v):
    /// the mirrored boat's box and a texel round it. Outside it the probe is not cleared.
    pub region: [f32; 4],
}

impl ProbeUniform {
    /// The probe switched off: the shading shows the sky wherever the trace misses.
    pub fn off() -> Self {
        Zeroable::zeroed()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_sizes_match_wgsl_layouts() {
        assert_eq!(std::mem::size_of::<CameraUniform>(), 5 * 64 + 32);
        assert_eq!(std::mem::size_of::<LightUniform>(), 48);
        assert_eq!(std::mem::size_of::<WaterUniform>(), MAX_WAVES * 32 + 80);
        assert_eq!(std::mem::size_of::<SsrUniform>(), 64);
        assert_eq!(std::mem::size_of::<BoatUniform>(), 3 * 64 + 32);
        assert_eq!(std::mem::size_of::<ProbeUniform>(), 2 * 64 + 64);
    }

    #[test]
    fn hits_are_seen_from_the_water_only_with_a_material_and_the_setting() {
        let water = WaterUniform::new(&WaterSettings::default(), 0.0);
        let material = crate::scene::BoatMaterial { specular: 0.5, shininess: 20.0 };
        let on = water.with_hits(&SsrSettings::default(), Some(&material));
        assert_eq!(on.hits, [0.5, 20.0, 1.0, 1.0]);
        assert_eq!(water.with_hits(&SsrSettings::default(), None).hits[2], 0.0, "no material: the camera's colour");
        let seed = water.with_hits(&SsrSettings::seed(), Some(&material));
        assert_eq!(seed.hits[2], 0.0, "the seed shows the camera's colour");
        let off = water.with_hits(&SsrSettings { enabled: false, ..SsrSettings::default() }, Some(&material));
        assert_eq!(off.hits[3], 0.0, "without the trace the probe answers alone");
    }

    #[test]
    fn ssr_settings_reach_the_uniform() {
        let s = SsrSettings {
            max_steps: 77,
            step_size: 0.3,
            bias: 0.2,
            refine: false,
            refine_steps: 5,
            refine_bias: 0.05,
            enabled: true,
            thickness: 0.7,
            stride: 3,
            max_iterations: 99,
            validation: HitValidation::off(),
            ..SsrSettings::default()
        };
        let u = SsrUniform::from(&s);
        assert_eq!((u.max_steps, u.refine_steps, u.flags, u.stride, u.max_iterations), (77, 0, ssr_flags::ENABLED, 3, 99));
        assert_eq!((u.step_size, u.bias, u.refine_bias, u.thickness, u.camera_fade), (0.3, 0.2, 0.05, 0.7, 1.0));
        let u = SsrUniform::from(&SsrSettings { refine: true, enabled: false, validation: HitValidation::default(), ..s });
        assert_eq!(u.refine_steps, 5);
        let all = ssr_flags::REFINE
            | ssr_flags::REJECT_OFFSCREEN
            | ssr_flags::REJECT_BACKGROUND
            | ssr_flags::REJECT_BACKFACES
            | ssr_flags::CONFIDENCE
            | ssr_flags::EXACT;
        assert_eq!(u.flags, all);
    }

    #[test]
    fn fresnel_reaches_the_water_uniform() {
        let on = WaterUniform::new(&WaterSettings { fresnel: true, fresnel_f0: 0.04, ..Default::default() }, 0.0);
        assert_eq!(on.fresnel[..2], [1.0, 0.04]);
        let off = WaterUniform::new(&WaterSettings { fresnel: false, ..Default::default() }, 0.0);
        assert_eq!(off.fresnel[0], 0.0);
    }
}
