//! The boat scene's frame: the seed's three passes plus the sky and the water clip,
//! recorded in data-flow order into one encoder.

use crate::camera::Camera;
use crate::context::GpuContext;
use crate::error::{RendererError, SettingsError, SizeError};
use crate::passes::{BoatPass, SkyPass, WaterBindings, WaterFrame, WaterInputs, WaterPass, WaterTargets};
use crate::scene::Scene;
use crate::settings::{SkySettings, SsrSettings, SunSettings, WaterSettings};
use crate::targets::SceneTargets;
use crate::timing::{GpuTimer, PassTimings};
use crate::uniforms::{BoatUniform, CameraUniform, LightUniform};

/// Names of the timed passes, in recording order.
pub const PASS_NAMES: [&str; 5] = ["boat", "clip", "sky", "water", "overlay"];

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
    sky: SkyPass,
    water: WaterPass,
    water_bindings: WaterBindings,
    timer: Option<GpuTimer>,
}

impl Renderer {
    /// Validates `scene` and `ssr`, creates the passes and the targets.
    pub fn new(ctx: &GpuContext, config: RendererConfig, scene: Scene, ssr: SsrSettings) -> Result<Self, RendererError> {
        scene.validate()?;
        ssr.validate()?;
        if scene.boat.indices.is_empty() {
            return Err(RendererError::EmptyMesh);
        }
        let (device, queue) = (ctx.device.clone(), ctx.queue.clone());
        let targets = SceneTargets::new(&device, config.size, config.debug_outputs)?;
        let boat = BoatPass::new(&device, &scene.boat, &scene.water_clip, config.output_format);
        let sky = SkyPass::new(&device, &queue, &scene.sky, &scene.sun, config.output_format);
        let water = WaterPass::new(&device, &queue, config.output_format, &scene.water);
        let water_bindings = bind_water(&device, &water, &targets, &sky);
        let timer = GpuTimer::new(&device, &queue, &PASS_NAMES);
        Ok(Self { device, queue, config, scene, ssr, targets, boat, sky, water, water_bindings, timer })
    }

    /// Recreates the size-dependent targets (dropping the old ones); a zero size is refused
    /// and leaves the renderer as it was.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<(), SizeError> {
        if size == self.config.size {
            return Ok(());
        }
        self.targets = SceneTargets::new(&self.device, size, self.config.debug_outputs)?;
        self.water_bindings = bind_water(&self.device, &self.water, &self.targets, &self.sky);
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

    /// Replaces the SSR settings after validating them.
    pub fn set_ssr(&mut self, ssr: SsrSettings) -> Result<(), SettingsError> {
        ssr.validate()?;
        self.ssr = ssr;
        Ok(())
    }

    /// Replaces the water settings after validating them (rebuilding the grid if needed).
    pub fn set_water(&mut self, water: WaterSettings) -> Result<(), SettingsError> {
        water.validate()?;
        self.water.set_grid(&self.device, &water);
        self.scene.water = water;
        Ok(())
    }

    /// Replaces the sun and sky after validating them, re-baking the sky cube.
    pub fn set_lighting(&mut self, sun: SunSettings, sky: SkySettings) -> Result<(), SettingsError> {
        sun.validate()?;
        sky.validate()?;
        self.sky.set_sky(&self.device, &self.queue, &sky, &sun);
        self.water_bindings = bind_water(&self.device, &self.water, &self.targets, &self.sky);
        self.scene.sun = sun;
        self.scene.sky = sky;
        Ok(())
    }

    /// The intermediate and debug targets of the last frame.
    pub fn targets(&self) -> &SceneTargets {
        &self.targets
    }

    /// Records one frame into `encoder`, drawing into `output` (of the configured format and
    /// size). Uniforms are uploaded through the queue, so submit before the next `render`.
    pub fn render(&mut self, encoder: &mut wgpu::CommandEncoder, output: &wgpu::TextureView, frame: &FrameInput) {
        let (w, h) = self.config.size;
        let scene = &self.scene;
        let camera = CameraUniform::new(&frame.camera, w, h);
        let light = LightUniform::new(&scene.sun, &scene.sky);
        let model = scene.boat_transform(frame.time);
        self.boat.prepare(&self.queue, &camera, &light, &BoatUniform::new(model, &frame.camera, &scene.material, None));
        self.sky.prepare(&self.queue, &camera);
        self.water.prepare(
            &self.queue,
            &WaterFrame {
                camera: &frame.camera,
                size: (w, h),
                time: frame.time,
                water: &scene.water,
                sun: &scene.sun,
                sky: &scene.sky,
                ssr: &self.ssr,
            },
        );

        let t = &self.targets;
        let ts = |i: usize| self.timer.as_ref().map(|timer| timer.pass(i));
        // boat -> scene colour + depth; cap -> clip depth; sky -> output;
        // water (reads scene colour, depth, clip depth, sky) -> output; boat -> output.
        self.boat.record_scene(encoder, &t.scene_color.view, &t.scene_depth.view, ts(0));
        self.boat.record_clip(encoder, &t.clip_depth.view, ts(1));
        self.sky.record(encoder, output, ts(2));
        let debug = t.debug.as_ref().map(|d| (&d.reflection.view, &d.aux.view));
        self.water.record(encoder, &self.water_bindings, &WaterTargets { color: output, depth: &t.output_depth.view, debug }, ts(3));
        self.boat.record_overlay(encoder, output, &t.output_depth.view, ts(4));
        if let Some(timer) = &self.timer {
            timer.resolve(encoder);
        }
    }

    /// GPU time of each pass of the last submitted frame (waits for it); `None` without
    /// timestamp support.
    pub fn read_timings(&self) -> Option<PassTimings> {
        self.timer.as_ref()?.read(&self.device)
    }
}

fn bind_water(device: &wgpu::Device, water: &WaterPass, targets: &SceneTargets, sky: &SkyPass) -> WaterBindings {
    water.bind(
        device,
        &WaterInputs {
            scene_color: &targets.scene_color.view,
            scene_depth: &targets.scene_depth.view,
            clip_depth: Some(&targets.clip_depth.view),
            environment: sky.cube_view(),
        },
    )
}
