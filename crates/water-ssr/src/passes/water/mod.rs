//! The water with screen-space reflections, usable on its own (`docs/method.md`, "Passes").
//!
//! [`WaterPass`] records four passes: the surface (mesh into position, normal and depth),
//! the depth pyramid and the trace ([`SsrPass`]), and the shading over the caller's colour.
//! It knows nothing of boats: it reads any scene's colour, depth and (optionally) normal
//! views, an environment cube for misses, and optionally a clip depth (water behind it is
//! not drawn, for the insides of hulls).

pub mod shade;
pub mod surface;

use shade::{ShadeInputs, ShadeTargets, WaterShadePass};
use surface::{SurfaceGroups, SurfaceTargets, WaterSurfacePass};

use crate::camera::Camera;
use crate::passes::ssr::{Misses, SceneTriangles, SsrInputs, SsrPass, SsrTargets, SsrTimestamps};
use crate::passes::WaterRows;
use crate::scene::{BoatMaterial, MeshView};
use crate::settings::{SkySettings, SsrSettings, SunSettings, WaterSettings};
use crate::targets::{Target, DEPTH_FORMAT, NORMAL_FORMAT, POSITION_FORMAT};
use crate::uniforms::{CameraUniform, LightUniform, ProbeUniform, WaterUniform};

/// The textures the water pass reads, all of `size` except the environment.
pub struct WaterInputs<'a> {
    /// Width and height of the views, in pixels; at least 1 each.
    pub size: (u32, u32),
    /// The scene without the water: Rgba16Float or any filterable float format, cleared to
    /// transparent black.
    pub scene_color: &'a wgpu::TextureView,
    /// The scene's depth, `Depth32Float`, standard (not reversed) depth.
    pub scene_depth: &'a wgpu::TextureView,
    /// The scene's world-space normals turned toward the camera (any float format, xyz);
    /// `None` turns the back-face test of hit validation off.
    pub scene_normal: Option<&'a wgpu::TextureView>,
    /// Water fragments behind this depth are not drawn (hull openings); `None` clips nothing.
    pub clip_depth: Option<&'a wgpu::TextureView>,
    /// Environment cube map in linear radiance, shown where SSR misses.
    pub environment: &'a wgpu::TextureView,
    /// The scene's triangles and which one each pixel shows, for the trace's exact hit test;
    /// `None` keeps the thickness test alone.
    pub triangles: Option<SceneTriangles<'a>>,
    /// A planar reflection probe to fall back on where SSR has no answer, read as
    /// [`WaterFrame::probe`] says (`docs/method.md`, "The planar fallback"); `None`: none.
    pub probe: Option<ProbeViews<'a>>,
}

/// The planar probe's targets as the water shading reads them
/// ([`crate::passes::ProbeTargets`]).
#[derive(Clone, Copy)]
pub struct ProbeViews<'a> {
    /// Premultiplied colour, filterable float, alpha = coverage.
    pub color: &'a wgpu::TextureView,
    /// `Depth32Float`: faces and edges together.
    pub depth: &'a wgpu::TextureView,
    /// [`crate::passes::planar::PROBE_SURFACE_FORMAT`]: the faces' depth alone.
    pub surface: &'a wgpu::TextureView,
}

/// Everything the water pass keeps per set of [`WaterInputs`]: its intermediate targets
/// (surface position and normal, trace outputs, depth pyramid) and bind groups. Make it
/// again with [`WaterPass::bind`] when the inputs are recreated or resized.
pub struct WaterBindings {
    /// World position of the water, w = 1 on water.
    pub surface_position: Target,
    /// World-space analytic normal of the water, where `surface_position` says water (not
    /// cleared elsewhere).
    pub surface_normal: Target,
    /// The trace's outputs and the depth pyramid.
    pub ssr: SsrTargets,
    /// The shading's mask of the pixels that need the probe lookup, with the fallback on
    /// ([`ShadeTargets::mask`]).
    pub shade_mask: Target,
    /// Where the shading's first pass wants the probe lookup, with the fallback on
    /// ([`ShadeTargets::wanted`]).
    pub shade_wanted: Target,
    surface_groups: SurfaceGroups,
    shade_group: shade::ShadeGroups,
    /// Whether the inputs had scene normals (seeing hits from the water needs them).
    scene_normals: bool,
}

/// Where the water pass draws.
pub struct WaterTargets<'a> {
    /// Colour to draw over (loaded, not cleared), in the pass's output format.
    pub color: &'a wgpu::TextureView,
    /// Depth, `Depth32Float`; cleared and written by the water.
    pub depth: &'a wgpu::TextureView,
    /// Optional reflection layer and trace data (both `Rgba16Float`), cleared to zero.
    pub debug: Option<(&'a wgpu::TextureView, &'a wgpu::TextureView)>,
}

/// Timestamp writes for each of the water's passes; `Default` writes none.
#[derive(Default)]
pub struct WaterTimestamps<'a> {
    /// The surface pass.
    pub surface: Option<wgpu::RenderPassTimestampWrites<'a>>,
    /// The pyramid and the trace.
    pub ssr: SsrTimestamps<'a>,
    /// The shading pass.
    pub shade: Option<wgpu::RenderPassTimestampWrites<'a>>,
}

/// Everything that changes from frame to frame.
pub struct WaterFrame<'a> {
    /// The camera the scene was rendered with.
    pub camera: &'a Camera,
    /// Output size in pixels.
    pub size: (u32, u32),
    /// Animation time in seconds.
    pub time: f32,
    /// Waves and material.
    pub water: &'a WaterSettings,
    /// Sun light.
    pub sun: &'a SunSettings,
    /// Sky (for the ambient term).
    pub sky: &'a SkySettings,
    /// Tracing settings.
    pub ssr: &'a SsrSettings,
    /// How the shading reads [`WaterInputs::probe`]; zeroed: the fallback is off.
    pub probe: &'a ProbeUniform,
    /// The Blinn-Phong specular that [`WaterInputs::scene_color`] holds, lit from `camera`
    /// with [`WaterFrame::sun`]: with it, [`WaterInputs::scene_normal`] and
    /// [`SsrSettings::reshade`], each hit is seen from the water point instead
    /// (`docs/method.md`, "Hits seen from the water"); `None`: the hits keep the camera's colour.
    pub scene_material: Option<&'a BoatMaterial>,
    /// The farthest view depth, metres along the camera's view axis, of anything
    /// [`WaterInputs::scene_depth`] may hold, its hidden parts included (from the scene's
    /// bounding box, say): Hi-Z then skips the rays that start beyond it (by more than the
    /// thickness) and go away from the eye, which can meet nothing (`docs/method.md`, "Hi-Z").
    /// `None`: no bound, every ray is classified as before.
    pub scene_far: Option<f32>,
}

/// Water mesh, Gerstner displacement, SSR and shading.
pub struct WaterPass {
    surface: WaterSurfacePass,
    ssr: SsrPass,
    shade: WaterShadePass,
    no_clip: wgpu::TextureView,
    no_probe: wgpu::TextureView,
    no_probe_surface: wgpu::TextureView,
}

impl WaterPass {
    /// Builds the pipelines for `output_format`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, output_format: wgpu::TextureFormat) -> Self {
        Self {
            surface: WaterSurfacePass::new(device),
            ssr: SsrPass::new(device),
            shade: WaterShadePass::new(device, output_format),
            no_clip: far_depth_texel(device, queue),
            no_probe: super::texel_view(device, "WaterPass::no_probe", crate::targets::SCENE_COLOR_FORMAT, wgpu::TextureUsages::empty()),
            no_probe_surface: super::texel_view(
                device,
                "WaterPass::no_probe_surface",
                super::planar::PROBE_SURFACE_FORMAT,
                wgpu::TextureUsages::empty(),
            ),
        }
    }

    /// Creates the size-dependent targets and binds the scene textures the pass reads.
    pub fn bind(&self, device: &wgpu::Device, inputs: &WaterInputs<'_>) -> WaterBindings {
        let size = inputs.size;
        let surface_position = Target::new(device, "WaterBindings::surface_position", size, POSITION_FORMAT);
        let surface_normal = Target::new(device, "WaterBindings::surface_normal", size, NORMAL_FORMAT);
        let ssr_inputs = SsrInputs {
            scene_depth: inputs.scene_depth,
            scene_normal: inputs.scene_normal,
            surface_position: &surface_position.view,
            surface_normal: &surface_normal.view,
            triangles: inputs.triangles.clone(),
        };
        let ssr = self.ssr.targets(device, &ssr_inputs, size);
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let shade_mask = Target::with_usage(device, "WaterBindings::shade_mask", size, DEPTH_FORMAT, attachment);
        let sampled = attachment | wgpu::TextureUsages::TEXTURE_BINDING;
        let shade_wanted = Target::with_usage(device, "WaterBindings::shade_wanted", size, shade::WANTED_FORMAT, sampled);
        let shade_group = self.shade.bind(
            device,
            &ShadeInputs {
                surface_position: &surface_position.view,
                surface_normal: &surface_normal.view,
                ssr_hit: &ssr.hit.view,
                ssr_fetches: &ssr.fetches.view,
                scene_color: inputs.scene_color,
                scene_depth: inputs.scene_depth,
                environment: inputs.environment,
                // Without a probe: a transparent texel and the far-plane depth ("nothing"); the
                // lookup that would read the surface depth does not run.
                probe: inputs.probe.unwrap_or(ProbeViews { color: &self.no_probe, depth: &self.no_clip, surface: &self.no_probe_surface }),
                scene_normal: inputs.scene_normal.unwrap_or(self.ssr.no_normal()),
                wanted: &shade_wanted.view,
            },
        );
        let surface_groups = self.surface.bind(device, inputs.clip_depth.unwrap_or(&self.no_clip), size);
        WaterBindings {
            surface_position,
            surface_normal,
            ssr,
            shade_mask,
            shade_wanted,
            surface_groups,
            shade_group,
            scene_normals: inputs.scene_normal.is_some(),
        }
    }

    /// Uploads this frame's uniforms and water mesh (built for `frame.camera`, see
    /// [`MeshView`]). `frame.ssr` and `frame.water` must be valid (`validate()`).
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bindings: &WaterBindings, frame: &WaterFrame<'_>) {
        let camera = CameraUniform::new(frame.camera, frame.size.0, frame.size.1);
        let water = WaterUniform::new(frame.water, frame.time);
        let shading = water.with_hits(frame.ssr, frame.scene_material.filter(|_| bindings.scene_normals));
        let mesh = MeshView::new(frame.water, frame.camera, frame.size);
        let rows = WaterRows { first: frame.camera.first_row_below(frame.water.highest_level(), frame.size), size: frame.size };
        self.surface.prepare(device, queue, (&camera, &water), &mesh, rows);
        self.ssr.prepare(queue, &camera, &bindings.ssr, (frame.ssr, frame.scene_far), rows);
        self.shade.prepare(queue, &camera, &LightUniform::new(frame.sun, frame.sky), &shading, frame.probe, rows);
    }

    /// Records the pyramid, the surface, the trace and the shading over `targets.color`. The
    /// pyramid reads only the scene's depth and comes first: before the surface, the frame
    /// took 3.1 ms less at 1280x720 on llvmpipe (95% interval 1.1-4.8 ms of 134, paired
    /// frame by frame; no difference at 640x360: `docs/performance.md`).
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bindings: &WaterBindings,
        targets: &WaterTargets<'_>,
        timestamps: WaterTimestamps<'_>,
    ) {
        let surface =
            SurfaceTargets { position: &bindings.surface_position.view, normal: &bindings.surface_normal.view, depth: targets.depth };
        self.ssr.record_pyramid(encoder, &bindings.ssr, timestamps.ssr.pyramid);
        self.surface.record(encoder, &bindings.surface_groups, &surface, timestamps.surface);
        // The shading reads the hit only where the trace's mask is marked (`hit_mask`), or, at
        // half resolution, everywhere, where the trace clears it whatever `misses` says.
        self.ssr.record_trace(encoder, &bindings.ssr, timestamps.ssr.tracing, Misses::Unwritten);
        let shade = ShadeTargets {
            water: targets.depth,
            mask: &bindings.shade_mask.view,
            wanted: &bindings.shade_wanted.view,
            hits: self.ssr.hit_mask(&bindings.ssr),
        };
        self.shade.record(encoder, &bindings.shade_group, targets.color, shade, targets.debug, timestamps.shade);
    }
}

/// A 1x1 depth texture at the far plane: "clip nothing".
fn far_depth_texel(device: &wgpu::Device, queue: &wgpu::Queue) -> wgpu::TextureView {
    let view = super::texel_view(device, "WaterPass::no_clip", DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("WaterPass::no_clip_clear") });
    drop(encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("WaterPass::no_clip_clear"),
        color_attachments: &[],
        depth_stencil_attachment: super::depth_attachment(&view, true),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    }));
    queue.submit([encoder.finish()]);
    view
}
