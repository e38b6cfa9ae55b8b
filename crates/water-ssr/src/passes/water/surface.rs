//! The water's geometry: the Gerstner-displaced mesh, writing world position and analytic
//! normal per pixel and the water's depth (`docs/method.md`, "The water surface pass").

use wgpu::util::DeviceExt;

use crate::scene::water_mesh::MeshUniform;
use crate::scene::{GridShape, MeshView};

use crate::passes::{
    color_attachment, depth_attachment, depth_state, opaque, texture_entry_for, uniform_buffer, uniform_entry, DepthReads,
};
use crate::settings::MAX_WAVES;
use crate::targets::{NORMAL_FORMAT, POSITION_FORMAT};
use crate::uniforms::{CameraUniform, WaterUniform};

/// The mesh's index buffer, for grids of at most `shape`, and how much of it this frame
/// draws. The vertex shader builds the vertices from their index: no vertex buffer.
struct MeshIndices {
    shape: GridShape,
    buffer: wgpu::Buffer,
    count: u32,
}

/// The group and binding of the nearest sampler that reads the clip depth where depth is read
/// as float ([`crate::shaders::depth_reads`]).
pub const DEPTH_SAMPLER: (u32, u32) = (0, 4);

/// The name of the override constant in `gerstner.wgsl` that fixes how many waves are summed.
const WAVE_COUNT_OVERRIDE: &str = "WAVE_COUNT";

/// Draws the water mesh into the position and normal targets and a depth target.
pub struct WaterSurfacePass {
    depth: DepthReads,
    camera: wgpu::Buffer,
    water: wgpu::Buffer,
    mesh_uniform: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    /// One pipeline per live wave count (index), built when a count is first drawn: the
    /// count is the shader's `WAVE_COUNT`, so that its loops unroll.
    pipelines: Vec<Option<wgpu::RenderPipeline>>,
    /// The live wave count of the last [`Self::prepare`].
    wave_count: usize,
    indices: Option<MeshIndices>,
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
    /// The pipeline; the mesh is built by [`Self::prepare`].
    pub fn new(device: &wgpu::Device) -> Self {
        let caps = crate::context::Capabilities::of(device);
        let depth = DepthReads::new(device, "WaterSurfacePass::depth_sampler", DEPTH_SAMPLER.1, wgpu::ShaderStages::FRAGMENT);
        let stages = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let mut entries = vec![
            uniform_entry(0, stages),
            uniform_entry(1, stages),
            texture_entry_for(wgpu::ShaderStages::FRAGMENT, 2, depth.sample_type(), wgpu::TextureViewDimension::D2),
            uniform_entry(3, wgpu::ShaderStages::VERTEX),
        ];
        entries.extend(depth.layout_entry());
        let layout = device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("WaterSurfacePass::layout"), entries: &entries });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("WaterSurfacePass::pipeline_layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("WaterSurfacePass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::water_surface_module(&caps).into()),
        });
        Self {
            depth,
            camera: uniform_buffer::<CameraUniform>(device, "WaterSurfacePass::camera"),
            water: uniform_buffer::<WaterUniform>(device, "WaterSurfacePass::water"),
            mesh_uniform: uniform_buffer::<MeshUniform>(device, "WaterSurfacePass::mesh"),
            layout,
            pipeline_layout,
            module,
            pipelines: (0..=MAX_WAVES).map(|_| None).collect(),
            wave_count: 0,
            indices: None,
        }
    }

    /// The pipeline summing `wave_count` waves.
    fn pipeline(&self, device: &wgpu::Device, wave_count: usize) -> wgpu::RenderPipeline {
        let constants = [(WAVE_COUNT_OVERRIDE, wave_count as f64)];
        let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!("WaterSurfacePass::pipeline_{wave_count}_waves")),
            layout: Some(&self.pipeline_layout),
            vertex: wgpu::VertexState {
                module: &self.module,
                entry_point: Some("vs_main"),
                compilation_options: options.clone(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
            depth_stencil: Some(depth_state(wgpu::CompareFunction::Less, true)),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &self.module,
                entry_point: Some("fs_main"),
                compilation_options: options,
                targets: &[opaque(POSITION_FORMAT), opaque(NORMAL_FORMAT)],
            }),
            multiview_mask: None,
            cache: None,
        })
    }

    /// The bind group over a clip depth (water behind it is not drawn).
    pub fn bind(&self, device: &wgpu::Device, clip_depth: &wgpu::TextureView) -> wgpu::BindGroup {
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: self.camera.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: self.water.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(clip_depth) },
            wgpu::BindGroupEntry { binding: 3, resource: self.mesh_uniform.as_entire_binding() },
        ];
        entries.extend(self.depth.group_entry());
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterSurfacePass::group"),
            layout: &self.layout,
            entries: &entries,
        })
    }

    /// Uploads this frame's camera, waves and mesh for `view`, rebuilding the index buffer
    /// when the largest grid of the view's kind and size changed, and building the pipeline
    /// for the live wave count if it is the first frame with that count.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, uniforms: (&CameraUniform, &WaterUniform), view: &MeshView) {
        self.wave_count = (uniforms.1.wave_count as usize).min(MAX_WAVES);
        if self.pipelines[self.wave_count].is_none() {
            self.pipelines[self.wave_count] = Some(self.pipeline(device, self.wave_count));
        }
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(uniforms.0));
        queue.write_buffer(&self.water, 0, bytemuck::bytes_of(uniforms.1));
        queue.write_buffer(&self.mesh_uniform, 0, bytemuck::bytes_of(&view.uniform()));
        let capacity = view.capacity();
        if self.indices.as_ref().is_none_or(|m| m.shape != capacity) {
            let indices = capacity.indices();
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("WaterSurfacePass::mesh_indices"),
                contents: bytemuck::cast_slice(&indices),
                usage: wgpu::BufferUsages::INDEX,
            });
            self.indices = Some(MeshIndices { shape: capacity, buffer, count: 0 });
        }
        // Row-major: this view's rows are a prefix of the capacity's indices.
        self.indices.as_mut().expect("built above").count = view.shape().index_count() as u32;
    }

    /// Draws the mesh of the last [`Self::prepare`].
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
        let Some(indices) = self.indices.as_ref().filter(|m| m.count > 0) else { return };
        let Some(pipeline) = &self.pipelines[self.wave_count] else { return };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.set_index_buffer(indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..indices.count, 0, 0..1);
    }
}
