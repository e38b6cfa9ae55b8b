//! The water's geometry: the Gerstner-displaced mesh, writing world position and analytic
//! normal per pixel and the water's depth (`docs/method.md`, "The water surface pass"). Two
//! render passes: the mesh writes the position, the undisplaced grid position and the depth;
//! a full-screen pass over the water's depth then evaluates the normal from the undisplaced
//! position, once per pixel rather than once per small triangle covering it.

use wgpu::util::DeviceExt;

use crate::scene::water_mesh::MeshUniform;
use crate::scene::{GridShape, MeshView};

use crate::passes::{
    color_attachment, depth_attachment, depth_state, fullscreen_pipeline_with, opaque, read_only_depth_attachment, span_two_passes,
    texture_entry, texture_entry_for, uniform_buffer, uniform_entry, Coverage, DepthReads, WaterRows,
};
use crate::settings::MAX_WAVES;
use crate::targets::{Target, NORMAL_FORMAT, POSITION_FORMAT, REST_FORMAT};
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

/// The pipelines of one live wave count: the mesh, then the normal.
struct SurfacePipelines {
    geometry: wgpu::RenderPipeline,
    normal: wgpu::RenderPipeline,
}

/// Draws the water mesh into the position and normal targets and a depth target.
pub struct WaterSurfacePass {
    depth: DepthReads,
    camera: wgpu::Buffer,
    water: wgpu::Buffer,
    mesh_uniform: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    normal_layout: wgpu::BindGroupLayout,
    normal_pipeline_layout: wgpu::PipelineLayout,
    normal_module: wgpu::ShaderModule,
    /// One set per live wave count (index), built when a count is first drawn: the count is
    /// the shaders' `WAVE_COUNT`, so that their loops unroll.
    pipelines: Vec<Option<SurfacePipelines>>,
    /// The live wave count of the last [`Self::prepare`].
    wave_count: usize,
    /// The rows that can show water, of the last [`Self::prepare`].
    rows: WaterRows,
    indices: Option<MeshIndices>,
}

/// Where the surface pass draws.
pub struct SurfaceTargets<'a> {
    /// World position, w = 1 on water ([`POSITION_FORMAT`]); cleared to zero.
    pub position: &'a wgpu::TextureView,
    /// World normal ([`NORMAL_FORMAT`]), written where water was drawn; elsewhere it keeps
    /// what it held.
    pub normal: &'a wgpu::TextureView,
    /// Depth (`Depth32Float`); cleared to far.
    pub depth: &'a wgpu::TextureView,
}

/// The surface pass's bind groups and its own target, for one clip depth and size
/// ([`WaterSurfacePass::bind`]).
pub struct SurfaceGroups {
    geometry: wgpu::BindGroup,
    normal: wgpu::BindGroup,
    /// The undisplaced grid position ([`REST_FORMAT`]), from the mesh to the normal.
    rest: Target,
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
        let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
        let normal_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("WaterSurfacePass::normal_layout"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::FRAGMENT), texture_entry(1, unfilterable, wgpu::TextureViewDimension::D2)],
        });
        let normal_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("WaterSurfacePass::normal_pipeline_layout"),
            bind_group_layouts: &[Some(&normal_layout)],
            immediate_size: 0,
        });
        let normal_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("WaterSurfacePass::normal_shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::water_normal_module().into()),
        });
        Self {
            depth,
            camera: uniform_buffer::<CameraUniform>(device, "WaterSurfacePass::camera"),
            water: uniform_buffer::<WaterUniform>(device, "WaterSurfacePass::water"),
            mesh_uniform: uniform_buffer::<MeshUniform>(device, "WaterSurfacePass::mesh"),
            layout,
            pipeline_layout,
            module,
            normal_layout,
            normal_pipeline_layout,
            normal_module,
            pipelines: (0..=MAX_WAVES).map(|_| None).collect(),
            wave_count: 0,
            rows: WaterRows::default(),
            indices: None,
        }
    }

    /// The pipelines summing `wave_count` waves.
    fn pipelines(&self, device: &wgpu::Device, wave_count: usize) -> SurfacePipelines {
        let constants = [(WAVE_COUNT_OVERRIDE, wave_count as f64)];
        let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
        let geometry = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!("WaterSurfacePass::geometry_{wave_count}_waves")),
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
                targets: &[opaque(POSITION_FORMAT), opaque(REST_FORMAT)],
            }),
            multiview_mask: None,
            cache: None,
        });
        let normal = fullscreen_pipeline_with(
            device,
            &format!("WaterSurfacePass::normal_{wave_count}_waves"),
            (&self.normal_pipeline_layout, &self.normal_module),
            "fs_normal",
            &[opaque(NORMAL_FORMAT)],
            Coverage::Depth,
            &constants,
        );
        SurfacePipelines { geometry, normal }
    }

    /// The bind groups over a clip depth (water behind it is not drawn), with the pass's own
    /// target for output `size`.
    pub fn bind(&self, device: &wgpu::Device, clip_depth: &wgpu::TextureView, size: (u32, u32)) -> SurfaceGroups {
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: self.camera.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: self.water.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(clip_depth) },
            wgpu::BindGroupEntry { binding: 3, resource: self.mesh_uniform.as_entire_binding() },
        ];
        entries.extend(self.depth.group_entry());
        let geometry = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterSurfacePass::group"),
            layout: &self.layout,
            entries: &entries,
        });
        let rest = Target::new(device, "WaterSurfacePass::rest", size, REST_FORMAT);
        let normal = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterSurfacePass::normal_group"),
            layout: &self.normal_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.water.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&rest.view) },
            ],
        });
        SurfaceGroups { geometry, normal, rest }
    }

    /// Uploads this frame's camera, waves and mesh for `view`, rebuilding the index buffer
    /// when the largest grid of the view's kind and size changed, and building the pipelines
    /// for the live wave count if it is the first frame with that count. The normal is
    /// evaluated only on `rows`.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        uniforms: (&CameraUniform, &WaterUniform),
        view: &MeshView,
        rows: WaterRows,
    ) {
        self.wave_count = (uniforms.1.wave_count as usize).min(MAX_WAVES);
        self.rows = rows;
        if self.pipelines[self.wave_count].is_none() {
            self.pipelines[self.wave_count] = Some(self.pipelines(device, self.wave_count));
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

    /// Draws the mesh of the last [`Self::prepare`], then the normal under it; the
    /// timestamps span both.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        groups: &SurfaceGroups,
        targets: &SurfaceTargets<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let (geometry_time, normal_time) = span_two_passes(timestamps);
        let pipelines = self.pipelines[self.wave_count].as_ref();
        let clear = Some(wgpu::Color::TRANSPARENT);
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("WaterSurfacePass::pass"),
                // The undisplaced position is read only where the water's depth was written,
                // by the fragment that wrote it: no clear (nor for the normal below, which is
                // read only where the position says water).
                color_attachments: &[color_attachment(targets.position, clear), color_attachment(&groups.rest.view, None)],
                depth_stencil_attachment: depth_attachment(targets.depth, true),
                timestamp_writes: geometry_time,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if let (Some(indices), Some(pipelines)) = (self.indices.as_ref().filter(|m| m.count > 0), pipelines) {
                pass.set_pipeline(&pipelines.geometry);
                pass.set_bind_group(0, &groups.geometry, &[]);
                pass.set_index_buffer(indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..indices.count, 0, 0..1);
            }
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("WaterSurfacePass::normal_pass"),
            color_attachments: &[color_attachment(targets.normal, None)],
            depth_stencil_attachment: read_only_depth_attachment(targets.depth),
            timestamp_writes: normal_time,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let Some(pipelines) = pipelines else { return };
        self.rows.scissor(&mut pass);
        pass.set_pipeline(&pipelines.normal);
        pass.set_bind_group(0, &groups.normal, &[]);
        pass.draw(0..3, 0..1);
    }
}
