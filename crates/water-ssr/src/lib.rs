//! # water-ssr
//!
//! Real-time water reflections with screen-space reflections (SSR) on wgpu: the three-pass
//! method of the seed report (scene into an offscreen colour + depth target, water with a
//! view-space ray march and binary-search refinement reading it, scene again on top), a
//! Gerstner-wave water surface lit with Blinn-Phong, and a baked sky for what SSR cannot see.
//!
//! [`Renderer`] draws the embedded boat scene (or any [`Scene`]) into any texture view.
//! [`passes::WaterPass`] is the SSR water on its own, for any wgpu program that already
//! renders a colour and a depth target:
//!
//! ```no_run
//! use water_ssr::passes::{WaterFrame, WaterInputs, WaterPass, WaterTargets};
//! use water_ssr::{Camera, SkySettings, SsrSettings, SunSettings, WaterSettings};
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
//!     let pass = WaterPass::new(device, queue, wgpu::TextureFormat::Rgba8UnormSrgb, &water);
//!     // After creating or resizing your targets:
//!     let inputs = WaterInputs { scene_color: my_scene_color, scene_depth: my_scene_depth, clip_depth: None, environment: my_sky_cube };
//!     let bindings = pass.bind(device, &inputs);
//!     // Every frame:
//!     let (sun, sky, ssr) = (SunSettings::default(), SkySettings::default(), SsrSettings::default());
//!     pass.prepare(queue, &WaterFrame { camera, size, time, water: &water, sun: &sun, sky: &sky, ssr: &ssr });
//!     pass.record(encoder, &bindings, &WaterTargets { color: frame, depth: frame_depth, debug: None }, None);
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
pub use context::GpuContext;
pub use error::{ContextError, ReadbackError, RendererError, SettingsError, SizeError};
pub use offscreen::{Offscreen, OFFSCREEN_FORMAT};
pub use renderer::{FrameInput, Renderer, RendererConfig, PASS_NAMES};
pub use scene::{Mesh, Scene, Vertex};
pub use settings::{SkySettings, SsrSettings, SunSettings, WaterSettings, Wave, MAX_WAVES};
pub use timing::PassTimings;
