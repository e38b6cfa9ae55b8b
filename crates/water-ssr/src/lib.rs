//! # water-ssr
//!
//! Real-time water reflections with screen-space reflections (SSR) on wgpu
//! (`docs/method.md`): the scene into an offscreen colour, normal and depth target; the
//! water's surface; a depth pyramid and a reflection trace (the seed's linear march,
//! screen-space DDA or Hi-Z, [`TraceMethod`]) with hit validation; the water shaded with
//! Blinn-Phong and Schlick's Fresnel over a baked sky for what SSR cannot see; the scene
//! again on top.
//!
//! [`Renderer`] draws the embedded boat scene (or any [`Scene`]) into any texture view.
//! [`passes::WaterPass`] is the SSR water on its own, for any wgpu program that already
//! renders a colour and a depth target:
//!
//! ```no_run
//! use water_ssr::passes::{WaterFrame, WaterInputs, WaterPass, WaterTargets};
//! use water_ssr::{Camera, SkySettings, SsrSettings, SunSettings, WaterSettings};
//! use water_ssr::uniforms::ProbeUniform;
//!
//! # #[allow(clippy::too_many_arguments)]
//! fn draw_water(
//!     device: &wgpu::Device,
//!     queue: &wgpu::Queue,
//!     encoder: &mut wgpu::CommandEncoder,
//!     my_scene_color: &wgpu::TextureView, // Rgba16Float, cleared to transparent black
//!     my_scene_depth: &wgpu::TextureView, // Depth32Float
//!     my_sky_cube: &wgpu::TextureView,    // any filterable float cube map
//!     frame: &wgpu::TextureView,          // Rgba8UnormSrgb, already holding the background
//!     frame_depth: &wgpu::TextureView,    // Depth32Float, same size
//!     camera: &Camera,
//!     size: (u32, u32),
//!     time: f32,
//! ) {
//!     let water = WaterSettings::default();
//!     // Once:
//!     let mut pass = WaterPass::new(device, queue, wgpu::TextureFormat::Rgba8UnormSrgb);
//!     // After creating or resizing your targets (this also makes the pass's own targets):
//!     let inputs = WaterInputs {
//!         size,
//!         scene_color: my_scene_color,
//!         scene_depth: my_scene_depth,
//!         scene_normal: None, // camera-facing normals, if you have them, for the back-face test
//!         clip_depth: None,
//!         environment: my_sky_cube,
//!         triangles: None, // your mesh and per-pixel triangle ids, for the exact hit test
//!         probe: None,
//!     };
//!     let bindings = pass.bind(device, &inputs);
//!     // Every frame:
//!     let (sun, sky, ssr) = (SunSettings::default(), SkySettings::default(), SsrSettings::default());
//!     pass.prepare(device, queue, &bindings, &WaterFrame { camera, size, time, water: &water, sun: &sun, sky: &sky, ssr: &ssr, probe: &ProbeUniform::off(), scene_material: None, scene_far: None });
//!     let targets = WaterTargets { color: frame, depth: frame_depth, debug: None };
//!     pass.record(encoder, &bindings, &targets, Default::default());
//! }
//! ```

pub mod camera;
pub mod context;
pub mod error;
pub mod mirror;
pub mod offscreen;
pub mod passes;
pub mod readback;
pub mod renderer;
pub mod scene;
pub mod settings;
pub mod shaders;
pub mod sky;
pub mod targets;
pub mod timing;
pub mod uniforms;
pub mod waves;

pub use camera::Camera;
pub use context::{Capabilities, GpuContext, LimitsRequest};
pub use error::{ContextError, ReadbackError, RendererError, SettingsError, SizeError};
pub use offscreen::{Offscreen, OFFSCREEN_FORMAT};
pub use renderer::{FrameInput, FramePass, Renderer, RendererConfig, PASS_NAMES};
pub use scene::{BoatTexture, Mesh, MeshPart, Scene, TextureImage, Vertex, Wrap};
pub use settings::{
    Fallback, HitValidation, PlanarSettings, ProbeLookup, SkySettings, SsrSettings, SunSettings, TraceMethod, TraceResolution,
    WaterMeshKind, WaterSettings, Wave, MAX_WAVES,
};
pub use timing::PassTimings;
