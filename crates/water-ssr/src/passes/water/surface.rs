//! The water's geometry: the Gerstner-displaced grid, writing world position and analytic
//! normal per pixel and the water's depth (`docs/method.md`, "The water surface pass").

use wgpu::util::DeviceExt;

use crate::passes::{color_attachment, depth_attachment, depth_state, opaque, texture_entry_for, uniform_buffer, uniform_entry};
use crate::scene::water_grid;
use crate::settings::WaterSettings;
use crate::targets::{NORMAL_FORMAT, POSITION_FORMAT};
use crate::uniforms::{CameraUniform, WaterUniform};

/// The grid's GPU buffers and what they were built for.
struct Grid {
    resolution: u32,
    extent: f32,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// Draws the water grid into the position and normal targets and a depth target.
pub struct WaterSurfacePass {
    camera: wgpu::Buffer,
    water: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    grid: Option<Grid>,
}

/// Where the surface pass draws.
pub struct SurfaceTargets<'a> {
    /// World position, w = 1 on water ([`POSITION_FORMAT`]); cleared to zero.
    pub position: &'a wgpu::TextureView,
    /// World normal ([`NORMAL_FORMAT`]); cleared to zero.
    pub normal: &'a wgpu::TextureView,
    /// Depth (`Depth32Float`); cleared to far.
    pub depth: &'a wgpu::TextureView,
}

impl WaterSurfacePass {
    /// The pipeline, and the grid for `water`.
    pub fn new(device: &wgpu::Device, water: &WaterSettings) -> Self {
        let stages = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("WaterSurfacePass::layout"),
            entries: &[
                uniform_entry(0, stages),
                uniform_entry(1, stages),
                texture_entry_for(wgpu::ShaderStages::FRAGMENT, 2, wgpu::TextureSampleType::Depth, wgpu::TextureViewDimension::D2),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("WaterSurfacePass::pipeline_layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("WaterSurfacePass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::water_surface_module().into()),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("WaterSurfacePass::pipeline"),
            layout: Some(&pipeline_layout),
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
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[opaque(POSITION_FORMAT), opaque(NORMAL_FORMAT)],
            }),
            multiview_mask: None,
            cache: None,
        });
        let mut pass = Self {
            camera: uniform_buffer::<CameraUniform>(device, "WaterSurfacePass::camera"),
            water: uniform_buffer::<WaterUniform>(device, "WaterSurfacePass::water"),
            layout,
            pipeline,
            grid: None,
        };
        pass.set_grid(device, water);
        pass
    }

    /// Rebuilds the grid when `water`'s resolution or extent changed.
    pub fn set_grid(&mut self, device: &wgpu::Device, water: &WaterSettings) {
        if self.grid.as_ref().is_some_and(|g| g.resolution == water.grid_resolution && g.extent == water.extent) {
            return;
        }
        let grid = water_grid(water.grid_resolution, water.extent);
        let init = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        self.grid = Some(Grid {
            resolution: water.grid_resolution,
            extent: water.extent,
            vertices: init("WaterSurfacePass::grid_vertices", bytemuck::cast_slice(&grid.positions), wgpu::BufferUsages::VERTEX),
            indices: init("WaterSurfacePass::grid_indices", bytemuck::cast_slice(&grid.indices), wgpu::BufferUsages::INDEX),
            index_count: grid.indices.len() as u32,
        });
    }

    /// The bind group over a clip depth (water behind it is not drawn).
    pub fn bind(&self, device: &wgpu::Device, clip_depth: &wgpu::TextureView) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterSurfacePass::group"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.camera.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: self.water.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(clip_depth) },
            ],
        })
    }

    /// Uploads this frame's camera and waves.
    pub fn prepare(&self, queue: &wgpu::Queue, camera: &CameraUniform, water: &WaterUniform) {
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(camera));
        queue.write_buffer(&self.water, 0, bytemuck::bytes_of(water));
    }

    /// Draws the grid.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        group: &wgpu::BindGroup,
        targets: &SurfaceTargets<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let clear = Some(wgpu::Color::TRANSPARENT);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("WaterSurfacePass::pass"),
            color_attachments: &[color_attachment(targets.position, clear), color_attachment(targets.normal, clear)],
            depth_stencil_attachment: depth_attachment(targets.depth, true),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let Some(grid) = &self.grid else { return };
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.set_vertex_buffer(0, grid.vertices.slice(..));
        pass.set_index_buffer(grid.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..grid.index_count, 0, 0..1);
    }
}
