//! The water's geometry: the Gerstner-displaced mesh, writing world position and analytic
//! normal per pixel and the water's depth (`docs/method.md`, "The water surface pass").

use wgpu::util::DeviceExt;

use crate::scene::{GridShape, MeshVertex, MeshView};

use crate::passes::{color_attachment, depth_attachment, depth_state, opaque, texture_entry_for, uniform_buffer, uniform_entry};
use crate::targets::{NORMAL_FORMAT, POSITION_FORMAT};
use crate::uniforms::{CameraUniform, WaterUniform};

/// What a set of mesh buffers was built for: buffers are rebuilt only when this changes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum MeshKey {
    /// The fixed grid, uploaded once.
    Fixed { resolution: u32, extent: f32 },
    /// Projected grids of at most this shape, vertices uploaded every frame.
    Projected(GridShape),
}

/// The mesh's GPU buffers and how much of them this frame draws.
struct MeshBuffers {
    key: MeshKey,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// Draws the water mesh into the position and normal targets and a depth target.
pub struct WaterSurfacePass {
    camera: wgpu::Buffer,
    water: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    mesh: Option<MeshBuffers>,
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
                    array_stride: std::mem::size_of::<MeshVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32],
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
        Self {
            camera: uniform_buffer::<CameraUniform>(device, "WaterSurfacePass::camera"),
            water: uniform_buffer::<WaterUniform>(device, "WaterSurfacePass::water"),
            layout,
            pipeline,
            mesh: None,
        }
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

    /// Uploads this frame's camera and waves and the mesh for `view`, rebuilding the mesh
    /// buffers when the kind of mesh or its largest shape changed.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, uniforms: (&CameraUniform, &WaterUniform), view: &MeshView) {
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(uniforms.0));
        queue.write_buffer(&self.water, 0, bytemuck::bytes_of(uniforms.1));
        let key = match *view {
            MeshView::Fixed { resolution, extent } => MeshKey::Fixed { resolution, extent },
            MeshView::Projected(_) => MeshKey::Projected(view.capacity()),
        };
        let rebuild = self.mesh.as_ref().is_none_or(|m| m.key != key);
        if let MeshKey::Fixed { .. } = key {
            if rebuild {
                let mesh = view.mesh();
                self.mesh = Some(mesh_buffers(device, key, bytemuck::cast_slice(&mesh.vertices), mesh.shape));
            }
            return;
        }
        let capacity = view.capacity();
        if rebuild {
            let zeros = vec![0u8; capacity.vertex_count() * std::mem::size_of::<MeshVertex>()];
            self.mesh = Some(mesh_buffers(device, key, &zeros, capacity));
        }
        let mesh = view.mesh();
        let buffers = self.mesh.as_mut().expect("built above");
        if !mesh.vertices.is_empty() {
            queue.write_buffer(&buffers.vertices, 0, bytemuck::cast_slice(&mesh.vertices));
        }
        // Row-major: this frame's rows are a prefix of the capacity's indices.
        buffers.index_count = mesh.shape.index_count() as u32;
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
        let Some(mesh) = self.mesh.as_ref().filter(|m| m.index_count > 0) else { return };
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
    }
}

/// Vertex and index buffers for a grid of `shape`, the vertices initialised from `vertices`.
fn mesh_buffers(device: &wgpu::Device, key: MeshKey, vertices: &[u8], shape: GridShape) -> MeshBuffers {
    let init = |label: &str, contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
    };
    let indices = shape.indices();
    MeshBuffers {
        key,
        vertices: init("WaterSurfacePass::mesh_vertices", vertices, wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST),
        indices: init("WaterSurfacePass::mesh_indices", bytemuck::cast_slice(&indices), wgpu::BufferUsages::INDEX),
        index_count: indices.len() as u32,
    }
}
