//! The boat scene's frame: boat, clip cap, planar probe, sky, water surface, depth pyramid,
//! trace, water shading and the boat again, recorded in data-flow order into one encoder
//! (`docs/method.md`, "Passes").

use crate::camera::Camera;
use crate::context::GpuContext;
use crate::error::{RendererError, SettingsError, SizeError};
use crate::passes::{
    BoatPass, OverlayInputs, OverlayPass, PlanarProbePass, ProbeFrame, ProbeTargets, ProbeViews, SceneTriangles, SkyPass, SsrTimestamps,
    TraceTimestamps, WaterBindings, WaterFrame, WaterInputs, WaterPass, WaterTargets, WaterTimestamps,
};
use crate::scene::{MeshView, Scene};
use crate::settings::{Fallback, SkySettings, SsrSettings, SunSettings, WaterSettings};
use crate::targets::SceneTargets;
use crate::timing::{FrameProfiler, PassTimings};
use crate::uniforms::{BoatUniform, CameraUniform, LightUniform};

/// The timed passes of a frame, in recording order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FramePass {
    /// The boat into the offscreen colour, normal and depth targets.
    Boat,
    /// The hull's water-clip cap.
    Clip,
    /// The planar reflection probe (only cleared unless the fallback is planar).
    Probe,
    /// The min-depth pyramid of the scene's depth (empty unless the method is Hi-Z).
    Pyramid,
    /// The water mesh into position, normal and depth.
    WaterSurface,
    /// The reflection trace.
    Trace,
    /// The half-resolution trace's upsample (empty at full resolution).
    Upsample,
    /// The full-resolution trace of the pixels the upsample could not blend (empty at full
    /// resolution).
    Retrace,
    /// The water's shading into the output.
    WaterShade,
    /// The sky into the output where there is no water.
    Sky,
    /// The scene's colour over the water.
    Overlay,
}

impl FramePass {
    /// Every pass, in recording order.
    pub const ALL: [FramePass; 11] = [
        FramePass::Boat,
        FramePass::Clip,
        FramePass::Probe,
        FramePass::Pyramid,
        FramePass::WaterSurface,
        FramePass::Trace,
        FramePass::Upsample,
        FramePass::Retrace,
        FramePass::WaterShade,
        FramePass::Sky,
        FramePass::Overlay,
    ];

    /// The pass called `name` ([`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Name in timings and reports.
    pub const fn name(self) -> &'static str {
        match self {
            FramePass::Boat => "boat",
            FramePass::Clip => "clip",
            FramePass::Probe => "probe",
            FramePass::Sky => "sky",
            FramePass::WaterSurface => "water surface",
            FramePass::Pyramid => "pyramid",
            FramePass::Trace => "trace",
            FramePass::Upsample => "upsample",
            FramePass::Retrace => "retrace",
            FramePass::WaterShade => "water shade",
            FramePass::Overlay => "overlay",
        }
    }
}

/// Names of the timed passes, in recording order ([`FramePass::name`] of [`FramePass::ALL`]).
pub const PASS_NAMES: [&str; FramePass::ALL.len()] = {
    let mut names = [""; FramePass::ALL.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = FramePass::ALL[i].name();
        i += 1;
    }
    names
};

/// How a [`Renderer`] is set up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RendererConfig {
    /// Output width and height in pixels; both at least 1.
    pub size: (u32, u32),
    /// Format of the views passed to [`Renderer::render`].
    pub output_format: wgpu::TextureFormat,
    /// Also write the reflection layer and trace data ([`SceneTargets::debug`]). Costs two
    /// extra Rgba16Float targets and their bandwidth.
    pub debug_outputs: bool,
}

/// What changes from frame to frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameInput {
    /// The camera.
    pub camera: Camera,
    /// Animation time in seconds (waves and the floating boat).
    pub time: f32,
}

/// Renders the boat scene with SSR water into any texture view of the configured format.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: RendererConfig,
    scene: Scene,
    ssr: SsrSettings,
    targets: SceneTargets,
    boat: BoatPass,
    probe: PlanarProbePass,
    probe_targets: ProbeTargets,
    sky: SkyPass,
    water: WaterPass,
    water_bindings: WaterBindings,
    overlay: OverlayPass,
    /// The overlay's bind group over [`Self::targets`].
    overlay_group: wgpu::BindGroup,
    profiler: FrameProfiler,
}

impl Renderer {
    /// Validates `scene` and `ssr` (a method the device cannot run is refused:
    /// [`crate::Capabilities::check_method`]), creates the passes and the targets.
    pub fn new(ctx: &GpuContext, config: RendererConfig, scene: Scene, ssr: SsrSettings) -> Result<Self, RendererError> {
        scene.validate()?;
        ssr.validate()?;
        ctx.capabilities().check_method(ssr.method)?;
        if scene.boat.indices.is_empty() {
            return Err(RendererError::EmptyMesh);
        }
        let (device, queue) = (ctx.device.clone(), ctx.queue.clone());
        let targets = SceneTargets::new(&device, config.size, config.debug_outputs)?;
        let boat = BoatPass::new(&device, &queue, &scene.boat, &scene.water_clip);
        let probe = PlanarProbePass::new(&device, &boat);
        let probe_targets = ProbeTargets::new(&device, config.size, &ssr);
        let sky = SkyPass::new(&device, &queue, &scene.sky, &scene.sun, config.output_format);
        let water = WaterPass::new(&device, &queue, config.output_format);
        let water_bindings = bind_water(&device, &water, &targets, &sky, &boat, &probe_targets);
        let overlay = OverlayPass::new(&device, config.output_format);
        let overlay_group = bind_overlay(&device, &overlay, &targets);
        let profiler = FrameProfiler::new(&device);
        Ok(Self {
            device,
            queue,
            config,
            scene,
            ssr,
            targets,
            boat,
            probe,
            probe_targets,
            sky,
            water,
            water_bindings,
            overlay,
            overlay_group,
            profiler,
        })
    }

    /// Recreates the size-dependent targets (dropping the old ones); a zero size is refused
    /// and leaves the renderer as it was.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<(), SizeError> {
        if size == self.config.size {
            return Ok(());
        }
        self.targets = SceneTargets::new(&self.device, size, self.config.debug_outputs)?;
        self.probe_targets = ProbeTargets::new(&self.device, size, &self.ssr);
        self.water_bindings = bind_water(&self.device, &self.water, &self.targets, &self.sky, &self.boat, &self.probe_targets);
        self.overlay_group = bind_overlay(&self.device, &self.overlay, &self.targets);
        self.config.size = size;
        Ok(())
    }

    /// Output size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.config.size
    }

    /// The scene being drawn.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The SSR settings in use.
    pub fn ssr(&self) -> &SsrSettings {
        &self.ssr
    }

    /// Replaces the SSR settings after validating them; a method the device cannot run (Hi-Z
    /// without compute: [`crate::Capabilities::check_method`]) is refused.
    pub fn set_ssr(&mut self, ssr: SsrSettings) -> Result<(), SettingsError> {
        ssr.validate()?;
        crate::context::Capabilities::of(&self.device).check_method(ssr.method)?;
        if (ssr.fallback, ssr.planar.scale, ssr.planar.margin) != (self.ssr.fallback, self.ssr.planar.scale, self.ssr.planar.margin) {
            self.probe_targets = ProbeTargets::new(&self.device, self.config.size, &ssr);
            self.water_bindings = bind_water(&self.device, &self.water, &self.targets, &self.sky, &self.boat, &self.probe_targets);
        }
        self.ssr = ssr;
        Ok(())
    }

    /// Replaces the water settings after validating them (the next frame rebuilds the mesh
    /// buffers if needed).
    pub fn set_water(&mut self, water: WaterSettings) -> Result<(), SettingsError> {
        water.validate()?;
        self.scene.water = water;
        Ok(())
    }

    /// Replaces the sun and sky after validating them, re-baking the sky cube.
    pub fn set_lighting(&mut self, sun: SunSettings, sky: SkySettings) -> Result<(), SettingsError> {
        sun.validate()?;
        sky.validate()?;
        self.sky.set_sky(&self.device, &self.queue, &sky, &sun);
        self.water_bindings = bind_water(&self.device, &self.water, &self.targets, &self.sky, &self.boat, &self.probe_targets);
        self.scene.sun = sun;
        self.scene.sky = sky;
        Ok(())
    }

    /// The intermediate and debug targets of the last frame.
    pub fn targets(&self) -> &SceneTargets {
        &self.targets
    }

    /// The UV rectangle of the planar probe that the last frame drew (min u, min v, max u,
    /// max v): outside it the probe holds older frames ([`crate::passes::planar::ProbeRegion`]).
    pub fn probe_region(&self) -> [f32; 4] {
        self.probe.region()
    }

    /// The planar probe's targets of the last frame (cleared unless the fallback is planar).
    pub fn probe_targets(&self) -> &ProbeTargets {
        &self.probe_targets
    }

    /// The water pass's size-dependent targets of the last frame: surface position and
    /// normal, the trace's outputs and the depth pyramid.
    pub fn water_targets(&self) -> &WaterBindings {
        &self.water_bindings
    }

    /// Records one frame into `encoder`, drawing into `output` (of the configured format and
    /// size). Uniforms are uploaded through the queue, so submit before the next `render`.
    pub fn render(&mut self, encoder: &mut wgpu::CommandEncoder, output: &wgpu::TextureView, frame: &FrameInput) {
        let (w, h) = self.config.size;
        let scene = &self.scene;
        let camera = CameraUniform::new(&frame.camera, w, h);
        let light = LightUniform::new(&scene.sun, &scene.sky);
        let mesh = MeshView::new(&scene.water, &frame.camera, (w, h));
        let model = scene.boat_transform_on(frame.time, &|xz| mesh.cell_at(xz));
        // Object space, once a frame: the probe's frustum and the trace's far bound both need it.
        let bounds = scene.boat.bounds();
        self.boat.prepare(&self.queue, &camera, &light, &BoatUniform::new(model, &frame.camera, &scene.material, None));
        self.sky.prepare(&self.queue, &camera);
        self.overlay.prepare(frame.camera.projection(w as f32 / h as f32) * frame.camera.view() * model, bounds, (w, h));
        let probe = self.probe.prepare(
            &self.queue,
            &ProbeFrame {
                camera: &frame.camera,
                size: (w, h),
                model,
                bounds,
                material: &scene.material,
                light: &light,
                ssr: &self.ssr,
                water_floor: scene.water.lowest_level(),
            },
        );
        self.water.prepare(
            &self.device,
            &self.queue,
            &self.water_bindings,
            &WaterFrame {
                camera: &frame.camera,
                size: (w, h),
                time: frame.time,
                water: &scene.water,
                sun: &scene.sun,
                sky: &scene.sky,
                ssr: &self.ssr,
                probe: &probe,
                scene_material: Some(&scene.material),
                scene_far: far_view_depth(&frame.camera, model, bounds),
            },
        );

        // boat -> scene colour, normal, depth; cap -> clip depth; mirrored boat -> probe;
        // scene depth -> pyramid; water surface -> position, normal, depth;
        // (pyramid, scene normal, water surface) -> trace -> hit texture (-> upsample -> retrace);
        // (hit texture, scene colour, probe, sky) -> water shading -> output;
        // sky -> output where the water's depth is empty; boat -> output.
        let t = &self.targets;
        let profiler = &self.profiler;
        let q = |p: FramePass, encoder: &mut wgpu::CommandEncoder| profiler.begin(p.name(), encoder);

        let query = q(FramePass::Boat, encoder);
        self.boat.record_scene(
            encoder,
            &t.scene_color.view,
            &t.scene_normal.view,
            &t.scene_triangle.view,
            &t.scene_depth.view,
            query.render_pass_timestamp_writes(),
        );
        profiler.end(encoder, query);
        let query = q(FramePass::Clip, encoder);
        self.boat.record_clip(encoder, &t.clip_depth.view, query.render_pass_timestamp_writes());
        profiler.end(encoder, query);
        let query = q(FramePass::Probe, encoder);
        let probe_on = self.ssr.fallback == Fallback::Planar;
        self.probe.record(encoder, &self.boat, &self.probe_targets, probe_on, query.render_pass_timestamp_writes());
        profiler.end(encoder, query);

        let debug = t.debug.as_ref().map(|d| (&d.reflection.view, &d.aux.view));
        let water =
            [FramePass::Pyramid, FramePass::WaterSurface, FramePass::Trace, FramePass::Upsample, FramePass::Retrace, FramePass::WaterShade];
        let [pyramid, surface, trace, upsample, retrace, shade] = water.map(|p| q(p, encoder));
        let timestamps = WaterTimestamps {
            surface: surface.render_pass_timestamp_writes(),
            ssr: SsrTimestamps {
                pyramid: pyramid.compute_pass_timestamp_writes(),
                tracing: TraceTimestamps {
                    trace: trace.render_pass_timestamp_writes(),
                    upsample: upsample.render_pass_timestamp_writes(),
                    retrace: retrace.render_pass_timestamp_writes(),
                },
            },
            shade: shade.render_pass_timestamp_writes(),
        };
        self.water.record(encoder, &self.water_bindings, &WaterTargets { color: output, depth: &t.output_depth.view, debug }, timestamps);
        for query in [pyramid, surface, trace, upsample, retrace, shade] {
            profiler.end(encoder, query);
        }
        // After the water, so that it shades only what the water left (the whole output is
        // then written by one or the other: nothing needs clearing).
        let query = q(FramePass::Sky, encoder);
        self.sky.record(encoder, output, &t.output_depth.view, query.render_pass_timestamp_writes());
        profiler.end(encoder, query);

        let query = q(FramePass::Overlay, encoder);
        self.overlay.record(encoder, &self.overlay_group, output, query.render_pass_timestamp_writes());
        profiler.end(encoder, query);
        self.profiler.resolve(encoder);
    }

    /// Ends the frame for the timings: call once the encoder [`Self::render`] recorded into
    /// has been submitted.
    pub fn end_frame(&mut self) {
        self.profiler.end_frame();
    }

    /// GPU time of each pass of the newest finished frame, without waiting for the GPU: a
    /// frame or more behind the last one submitted, `None` until one has finished (and always
    /// without timestamp support). For a render loop.
    pub fn poll_timings(&mut self) -> Option<PassTimings> {
        self.profiler.poll(&self.device, &self.queue)
    }

    /// GPU time of each pass of the last frame ended with [`Self::end_frame`], waiting for it;
    /// `None` without timestamp support.
    pub fn read_timings(&mut self) -> Option<PassTimings> {
        self.profiler.wait(&self.device, &self.queue)
    }

    /// Whether the passes are timed (the device has timestamp queries).
    pub fn has_timestamps(&self) -> bool {
        self.profiler.has_timestamps()
    }
}

/// The farthest view depth, metres, of a mesh with object-space `bounds` placed by `model`:
/// that of its box's farthest corner, which bounds every part of it, hidden or not.
fn far_view_depth(camera: &Camera, model: glam::Mat4, bounds: Option<(glam::Vec3, glam::Vec3)>) -> Option<f32> {
    let (lo, hi) = bounds?;
    let to_view = camera.view() * model;
    let corner = |i: u32| glam::Vec3::select(glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0), hi, lo);
    (0..8).map(|i| -to_view.transform_point3(corner(i)).z).reduce(f32::max)
}

fn bind_overlay(device: &wgpu::Device, overlay: &OverlayPass, targets: &SceneTargets) -> wgpu::BindGroup {
    let inputs = OverlayInputs {
        scene_color: &targets.scene_color.view,
        scene_depth: &targets.scene_depth.view,
        water_depth: &targets.output_depth.view,
    };
    overlay.bind(device, &inputs)
}

fn bind_water(
    device: &wgpu::Device,
    water: &WaterPass,
    targets: &SceneTargets,
    sky: &SkyPass,
    boat: &BoatPass,
    probe: &ProbeTargets,
) -> WaterBindings {
    water.bind(
        device,
        &WaterInputs {
            size: targets.size,
            scene_color: &targets.scene_color.view,
            scene_depth: &targets.scene_depth.view,
            scene_normal: Some(&targets.scene_normal.view),
            clip_depth: Some(&targets.clip_depth.view),
            environment: sky.cube_view(),
            triangles: boat.triangles().map(|buffers| SceneTriangles { ids: &targets.scene_triangle.view, buffers }),
            probe: Some(ProbeViews { color: &probe.color.view, depth: &probe.depth.view, surface: &probe.surface.view }),
        },
    )
}
