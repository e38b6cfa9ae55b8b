//! # water-ssr-reference
//!
//! Ground truth for the SSR water renderer: a CPU ray tracer of the same [`water_ssr::Scene`]
//! (boat, water-clip cap, Gerstner water, sun, sky) seen by the same [`water_ssr::Camera`],
//! with the GPU's own shading functions, and the metrics that judge a GPU frame against it.
//!
//! - [`render`] traces one ray through each pixel centre, where the GPU rasterises. The
//!   first surface is the boat (its albedo the vertex colour times its part's base-colour
//!   texture, sampled bilinearly at the base level at the interpolated texture coordinate;
//!   shaded with [`water_ssr::scene::shade_boat`] from the camera)
//!   or the water; water behind the water-clip cap is skipped, as the GPU discards it. The
//!   water is the GPU's displaced grid, triangle for triangle ([`water`]). At a water point
//!   the reflected ray is cast against the boat through parry3d's BVH; a hit is shaded with
//!   `shade_boat` seen from the water point, a miss takes [`water_ssr::sky::radiance`], and
//!   the water colour is composed exactly as `water.wgsl` does. Rows run in parallel (rayon).
//! - [`metrics::compare`] measures a GPU frame's debug outputs against the reference:
//!   hit-mask IoU, false- and missed-hit rates, FLIP and PSNR ([`metrics`]), and
//!   [`heatmap::heat_map`] draws the error.
//! - [`suite`] holds the fixed comparison cases, stored as data in `suite.toml`.
//!
//! What the reference leaves out, on purpose, because the GPU method does too: the reflected
//! ray sees only the boat and the sky (not the water itself: no wave-on-wave reflections),
//! one sample per pixel (no anti-aliasing), and the sky is evaluated exactly where the GPU
//! samples a baked cube map.
//!
//! ```
//! use water_ssr::{Camera, Scene};
//! let mut scene = Scene::default();
//! scene.water = scene.water.flat();
//! let image = water_ssr_reference::render(&scene, &Camera::default(), 0.0, (64, 36)).unwrap();
//! assert!(image.pixels.iter().any(|p| p.reflection_hit()));
//! ```

pub mod color;
pub mod heatmap;
pub mod metrics;
pub mod suite;
pub mod trace;
pub mod triangles;
pub mod water;

pub use metrics::{
    compare, fallback_effect, mean_flip_rgba8, Comparison, FallbackEffect, GpuFrame, HitClass, Metrics, MetricsConfig, MetricsError,
};
pub use suite::{Case, Suite, SuiteError};
pub use trace::{render, HitVisibility, Pixel, PixelKind, ReferenceImage, RenderError};
