//! The water's colour: a full-screen pass over the water pixels combining Blinn-Phong, the
//! traced reflection and the sky (`docs/method.md`, "Shading").

use crate::passes::{
    color_attachment, fullscreen_pipeline, linear_sampler, opaque, read_only_depth_attachment, sampler_entry, texture_entry,
    uniform_buffer, uniform_entry, Coverage, DepthReads,
};

/// Shading runs only where the surface pass drew water.
const WATER: Coverage = Coverage::Depth;
use crate::targets::DEBUG_FORMAT;
use crate::uniforms::{CameraUniform, LightUniform, ProbeUniform, WaterUniform};

/// The textures shading reads, all of the output's size except the sky cube.
pub struct ShadeInputs<'a> {
    /// Water world position, w = 1 on water.
    pub surface_position: &'a wgpu::TextureView,
    /// Water world normal.
    pub surface_normal: &'a wgpu::TextureView,
    /// The trace's hit texture.
    pub ssr_hit: &'a wgpu::TextureView,
    /// The trace's fetch counts.
    pub ssr_fetches: &'a wgpu::TextureView,
    /// The scene colour the hits read.
    pub scene_color: &'a wgpu::TextureView,
    /// The scene depth (for the visible-water debug mask).
    pub scene_depth: &'a wgpu::TextureView,
    /// Environment cube for what SSR cannot see.
    pub environment: &'a wgpu::TextureView,
    /// The planar probe's colour (premultiplied, filterable float) and depth.
    pub probe_color: &'a wgpu::TextureView,
    /// The planar probe's depth, `Depth32Float`.
    pub probe_depth: &'a wgpu::TextureView,
    /// The scene's normals turned toward the camera (float, xyz), or a zero texel.
    pub scene_normal: &'a wgpu::TextureView,
}

/// The group and binding of the nearest sampler that reads the scene's and the probe's depth
/// where depth is read as float ([`crate::shaders::depth_reads`]).
pub const DEPTH_SAMPLER: (u32, u32) = (1, 11);

/// Shades the water pixels over a colour target.
pub struct WaterShadePass {
    depth: DepthReads,
    camera: wgpu::Buffer,
    light: wgpu::Buffer,
    water: wgpu::Buffer,
    probe: wgpu::Buffer,
    uniform_group: wgpu::BindGroup,
    input_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// With the planar fallback's lookup compiled in, and without it.
    with_probe: ShadePipelines,
    without_probe: ShadePipelines,
    /// Whether this frame's probe uniform turns the fallback on.
    probe_on: bool,
}

/// The shading pipelines of one shader variant: into the output, and with the debug outputs.
struct ShadePipelines {
    main: wgpu::RenderPipeline,
    debug: wgpu::RenderPipeline,
}

impl WaterShadePass {
    /// Pipelines writing `output_format` (and, for debugging, the reflection layer and
    /// trace data).
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("WaterShadePass::uniform_layout"),
            entries: &[uniform_entry(0, fragment), uniform_entry(1, fragment), uniform_entry(2, fragment), uniform_entry(3, fragment)],
        });
        let camera = uniform_buffer::<CameraUniform>(device, "WaterShadePass::camera");
        let light = uniform_buffer::<LightUniform>(device, "WaterShadePass::light");
        let water = uniform_buffer::<WaterUniform>(device, "WaterShadePass::water");
        let probe = uniform_buffer::<ProbeUniform>(device, "WaterShadePass::probe");
        let uniform_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterShadePass::uniform_group"),
            layout: &uniform_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: water.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: probe.as_entire_binding() },
            ],
        });
        let caps = crate::context::Capabilities::of(device);
        let depth = DepthReads::new(device, "WaterShadePass::depth_sampler", DEPTH_SAMPLER.1, wgpu::ShaderStages::FRAGMENT);
        let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
        let float = wgpu::TextureSampleType::Float { filterable: true };
        let (d2, cube) = (wgpu::TextureViewDimension::D2, wgpu::TextureViewDimension::Cube);
        let mut entries = vec![
            texture_entry(0, unfilterable, d2),
            texture_entry(1, unfilterable, d2),
            texture_entry(2, unfilterable, d2),
            texture_entry(3, unfilterable, d2),
            texture_entry(4, float, d2),
            texture_entry(5, depth.sample_type(), d2),
            texture_entry(6, float, cube),
            sampler_entry(7),
            texture_entry(8, float, d2),
            texture_entry(9, depth.sample_type(), d2),
            texture_entry(10, unfilterable, d2),
        ];
        entries.extend(depth.layout_entry());
        let input_layout = device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("WaterShadePass::input_layout"), entries: &entries });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("WaterShadePass::pipeline_layout"),
            bind_group_layouts: &[Some(&uniform_layout), Some(&input_layout)],
            immediate_size: 0,
        });
        let debug_targets = [opaque(output_format), opaque(DEBUG_FORMAT), opaque(DEBUG_FORMAT)];
        let pipelines = |probe: bool| {
            let label = |name: &str| format!("WaterShadePass::{name}{}", if probe { "_probe" } else { "" });
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(&label("shader")),
                source: wgpu::ShaderSource::Wgsl(crate::shaders::water_shade_module(probe, &caps).into()),
            });
            ShadePipelines {
                main: fullscreen_pipeline(device, &label("pipeline"), &layout, &module, "fs_main", &[opaque(output_format)], WATER),
                debug: fullscreen_pipeline(device, &label("debug_pipeline"), &layout, &module, "fs_debug", &debug_targets, WATER),
            }
        };
        Self {
            with_probe: pipelines(true),
            without_probe: pipelines(false),
            probe_on: false,
            depth,
            camera,
            light,
            water,
            probe,
            uniform_group,
            input_layout,
            sampler: linear_sampler(device, "WaterShadePass::sampler"),
        }
    }

    /// The bind group over `inputs`.
    pub fn bind(&self, device: &wgpu::Device, inputs: &ShadeInputs<'_>) -> wgpu::BindGroup {
        let view = wgpu::BindingResource::TextureView;
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: view(inputs.surface_position) },
            wgpu::BindGroupEntry { binding: 1, resource: view(inputs.surface_normal) },
            wgpu::BindGroupEntry { binding: 2, resource: view(inputs.ssr_hit) },
            wgpu::BindGroupEntry { binding: 3, resource: view(inputs.ssr_fetches) },
            wgpu::BindGroupEntry { binding: 4, resource: view(inputs.scene_color) },
            wgpu::BindGroupEntry { binding: 5, resource: view(inputs.scene_depth) },
            wgpu::BindGroupEntry { binding: 6, resource: view(inputs.environment) },
            wgpu::BindGroupEntry { binding: 7, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            wgpu::BindGroupEntry { binding: 8, resource: view(inputs.probe_color) },
            wgpu::BindGroupEntry { binding: 9, resource: view(inputs.probe_depth) },
            wgpu::BindGroupEntry { binding: 10, resource: view(inputs.scene_normal) },
        ];
        entries.extend(self.depth.group_entry());
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterShadePass::input_group"),
            layout: &self.input_layout,
            entries: &entries,
        })
    }

    /// Uploads this frame's uniforms; a zeroed `probe` leaves the fallback off.
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        camera: &CameraUniform,
        light: &LightUniform,
        water: &WaterUniform,
        probe: &ProbeUniform,
    ) {
        self.probe_on = probe.box_min[3] > 0.5;
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(camera));
        queue.write_buffer(&self.probe, 0, bytemuck::bytes_of(probe));
        queue.write_buffer(&self.light, 0, bytemuck::bytes_of(light));
        queue.write_buffer(&self.water, 0, bytemuck::bytes_of(water));
    }

    /// Shades the water over `color` (loaded), where `water_depth` holds water; with
    /// `debug`, also writes the reflection layer and trace data (cleared to zero first).
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        group: &wgpu::BindGroup,
        color: &wgpu::TextureView,
        water_depth: &wgpu::TextureView,
        debug: Option<(&wgpu::TextureView, &wgpu::TextureView)>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut colors = vec![color_attachment(color, None)];
        if let Some((reflection, aux)) = debug {
            colors.push(color_attachment(reflection, Some(wgpu::Color::TRANSPARENT)));
            colors.push(color_attachment(aux, Some(wgpu::Color::TRANSPARENT)));
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("WaterShadePass::pass"),
            color_attachments: &colors,
            depth_stencil_attachment: read_only_depth_attachment(water_depth),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let pipelines = if self.probe_on { &self.with_probe } else { &self.without_probe };
        pass.set_pipeline(if debug.is_some() { &pipelines.debug } else { &pipelines.main });
        pass.set_bind_group(0, &self.uniform_group, &[]);
        pass.set_bind_group(1, group, &[]);
        pass.draw(0..3, 0..1);
    }
}
