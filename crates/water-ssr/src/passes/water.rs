//! The water surface with screen-space reflections (seed pass 2), usable on its own.
//!
//! The pass knows nothing of boats: it reads any scene's colour and depth views, an
//! environment cube for misses, and optionally a clip depth (water behind it is not drawn,
//! for the insides of hulls), and records into the caller's encoder and views.

use wgpu::util::DeviceExt;

use super::{color_attachment, depth_attachment, depth_state, linear_sampler, sampler_entry, texture_entry, uniform_buffer, uniform_entry};
use crate::camera::Camera;
use crate::scene::water_grid;
use crate::settings::{SkySettings, SsrSettings, SunSettings, WaterSettings};
use crate::targets::{DEBUG_FORMAT, DEPTH_FORMAT};
use crate::uniforms::{CameraUniform, LightUniform, SsrUniform, WaterUniform};

/// The textures the water pass reads.
pub struct WaterInputs<'a> {
    /// The scene without the water (the seed's pass 1 colour): Rgba16Float or any
    /// filterable float format, cleared to transparent black, same size as the output.
    pub scene_color: &'a wgpu::TextureView,
    /// The scene's depth, `Depth32Float`, standard (not reversed) depth, same size.
    pub scene_depth: &'a wgpu::TextureView,
    /// Water fragments behind this depth are not drawn (hull openings); `None` clips nothing.
    pub clip_depth: Option<&'a wgpu::TextureView>,
    /// Environment cube map in linear radiance, shown where SSR misses.
    pub environment: &'a wgpu::TextureView,
}

/// Bind group for one set of [`WaterInputs`]; make it again when the inputs are recreated.
pub struct WaterBindings(wgpu::BindGroup);

/// Where the water pass draws.
pub struct WaterTargets<'a> {
    /// Colour to draw over (loaded, not cleared), in the pass's output format.
    pub color: &'a wgpu::TextureView,
    /// Depth, `Depth32Float`; cleared and written by the water.
    pub depth: &'a wgpu::TextureView,
    /// Optional reflection layer and trace data (both `Rgba16Float`), cleared to zero.
    pub debug: Option<(&'a wgpu::TextureView, &'a wgpu::TextureView)>,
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
}

/// Water grid, Gerstner displacement, Blinn-Phong and SSR.
pub struct WaterPass {
    uniforms: [wgpu::Buffer; 4],
    uniform_group: wgpu::BindGroup,
    input_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    no_clip: wgpu::TextureView,
    pipeline: wgpu::RenderPipeline,
    debug_pipeline: wgpu::RenderPipeline,
    grid: Option<(u32, f32, wgpu::Buffer, wgpu::Buffer, u32)>,
}

impl WaterPass {
    /// Builds the pipelines for `output_format` and the grid for `water`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, output_format: wgpu::TextureFormat, water: &WaterSettings) -> Self {
        let stages = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("WaterPass::uniform_layout"),
            entries: &[uniform_entry(0, stages), uniform_entry(1, stages), uniform_entry(2, stages), uniform_entry(3, stages)],
        });
        let uniforms = [
            uniform_buffer::<CameraUniform>(device, "WaterPass::camera"),
            uniform_buffer::<LightUniform>(device, "WaterPass::light"),
            uniform_buffer::<WaterUniform>(device, "WaterPass::water"),
            uniform_buffer::<SsrUniform>(device, "WaterPass::ssr"),
        ];
        let uniform_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterPass::uniform_group"),
            layout: &uniform_layout,
            entries: &std::array::from_fn::<_, 4, _>(|i| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: uniforms[i].as_entire_binding(),
            }),
        });
        let float = wgpu::TextureSampleType::Float { filterable: true };
        let (d2, cube) = (wgpu::TextureViewDimension::D2, wgpu::TextureViewDimension::Cube);
        let input_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("WaterPass::input_layout"),
            entries: &[
                texture_entry(0, float, d2),
                texture_entry(1, wgpu::TextureSampleType::Depth, d2),
                texture_entry(2, wgpu::TextureSampleType::Depth, d2),
                texture_entry(3, float, cube),
                sampler_entry(4),
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("WaterPass::pipeline_layout"),
            bind_group_layouts: &[Some(&uniform_layout), Some(&input_layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("WaterPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::water_module().into()),
        });
        let color = |format| Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL });
        let pipeline = |label: &str, entry: &str, targets: &[Option<wgpu::ColorTargetState>]| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: 8,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &wgpu::vertex_attr_array![0 => Float32x2],
                    })],
                },
                primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
                depth_stencil: Some(depth_state(wgpu::CompareFunction::Less, true)),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let mut pass = Self {
            pipeline: pipeline("WaterPass::pipeline", "fs_main", &[color(output_format)]),
            debug_pipeline: pipeline(
                "WaterPass::debug_pipeline",
                "fs_debug",
                &[color(output_format), color(DEBUG_FORMAT), color(DEBUG_FORMAT)],
            ),
            uniforms,
            uniform_group,
            input_layout,
            sampler: linear_sampler(device, "WaterPass::sampler"),
            no_clip: far_depth_texel(device, queue),
            grid: None,
        };
        pass.set_grid(device, water);
        pass
    }

    /// Rebuilds the water grid when `water`'s resolution or extent changed.
    pub fn set_grid(&mut self, device: &wgpu::Device, water: &WaterSettings) {
        if matches!(&self.grid, Some((r, e, ..)) if *r == water.grid_resolution && *e == water.extent) {
            return;
        }
        let grid = water_grid(water.grid_resolution, water.extent);
        let init = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        let vertices = init("WaterPass::grid_vertices", bytemuck::cast_slice(&grid.positions), wgpu::BufferUsages::VERTEX);
        let indices = init("WaterPass::grid_indices", bytemuck::cast_slice(&grid.indices), wgpu::BufferUsages::INDEX);
        self.grid = Some((water.grid_resolution, water.extent, vertices, indices, grid.indices.len() as u32));
    }

    /// Binds the scene textures the pass reads.
    pub fn bind(&self, device: &wgpu::Device, inputs: &WaterInputs<'_>) -> WaterBindings {
        let view = wgpu::BindingResource::TextureView;
        WaterBindings(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterPass::input_group"),
            layout: &self.input_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: view(inputs.scene_color) },
                wgpu::BindGroupEntry { binding: 1, resource: view(inputs.scene_depth) },
                wgpu::BindGroupEntry { binding: 2, resource: view(inputs.clip_depth.unwrap_or(&self.no_clip)) },
                wgpu::BindGroupEntry { binding: 3, resource: view(inputs.environment) },
                wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            ],
        }))
    }

    /// Uploads this frame's uniforms.
    pub fn prepare(&self, queue: &wgpu::Queue, frame: &WaterFrame<'_>) {
        let camera = CameraUniform::new(frame.camera, frame.size.0, frame.size.1);
        queue.write_buffer(&self.uniforms[0], 0, bytemuck::bytes_of(&camera));
        queue.write_buffer(&self.uniforms[1], 0, bytemuck::bytes_of(&LightUniform::new(frame.sun, frame.sky)));
        queue.write_buffer(&self.uniforms[2], 0, bytemuck::bytes_of(&WaterUniform::new(frame.water, frame.time)));
        queue.write_buffer(&self.uniforms[3], 0, bytemuck::bytes_of(&SsrUniform::from(frame.ssr)));
    }

    /// Draws the water over `targets.color`.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bindings: &WaterBindings,
        targets: &WaterTargets<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut colors = vec![color_attachment(targets.color, None)];
        if let Some((reflection, aux)) = targets.debug {
            colors.push(color_attachment(reflection, Some(wgpu::Color::TRANSPARENT)));
            colors.push(color_attachment(aux, Some(wgpu::Color::TRANSPARENT)));
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("WaterPass::pass"),
            color_attachments: &colors,
            depth_stencil_attachment: depth_attachment(targets.depth, true),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let Some((_, _, vertices, indices, count)) = &self.grid else { return };
        pass.set_pipeline(if targets.debug.is_some() { &self.debug_pipeline } else { &self.pipeline });
        pass.set_bind_group(0, &self.uniform_group, &[]);
        pass.set_bind_group(1, &bindings.0, &[]);
        pass.set_vertex_buffer(0, vertices.slice(..));
        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..*count, 0, 0..1);
    }
}

/// A 1x1 depth texture at the far plane: "clip nothing".
fn far_depth_texel(device: &wgpu::Device, queue: &wgpu::Queue) -> wgpu::TextureView {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("WaterPass::no_clip"),
        size: wgpu::Extent3d { width: 1, height: 1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: DEPTH_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("WaterPass::no_clip_clear") });
    drop(encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("WaterPass::no_clip_clear"),
        color_attachments: &[],
        depth_stencil_attachment: depth_attachment(&view, true),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    }));
    queue.submit([encoder.finish()]);
    view
}
