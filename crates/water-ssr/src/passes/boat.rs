//! The boat: drawn into the offscreen scene target with its normals, as the water-clip cap,
//! and over the water into the final image (`docs/method.md`, "Passes").

use wgpu::util::DeviceExt;

use super::{color_attachment, depth_attachment, depth_state, opaque, uniform_buffer, uniform_entry};
use crate::scene::{Mesh, Vertex};
use crate::targets::{NORMAL_FORMAT, SCENE_COLOR_FORMAT};
use crate::uniforms::{BoatUniform, CameraUniform, LightUniform};

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, mesh: &Mesh, label: &str) -> Option<Self> {
        if mesh.indices.is_empty() {
            return None;
        }
        let init = |suffix: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(&format!("{label}_{suffix}")), contents, usage })
        };
        Some(Self {
            vertices: init("vertices", bytemuck::cast_slice(&mesh.vertices), wgpu::BufferUsages::VERTEX),
            indices: init("indices", bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX),
            count: mesh.indices.len() as u32,
        })
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.count, 0, 0..1);
    }
}

/// Draws a triangle mesh with Blinn-Phong lighting; also its water-clip cap, depth only.
pub struct BoatPass {
    camera: wgpu::Buffer,
    light: wgpu::Buffer,
    boat: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    scene_pipeline: wgpu::RenderPipeline,
    overlay_pipeline: wgpu::RenderPipeline,
    clip_pipeline: wgpu::RenderPipeline,
    mesh: Option<GpuMesh>,
    clip: Option<GpuMesh>,
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 3] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3];

impl BoatPass {
    /// Pipelines for the scene target and for `output_format`, and buffers for the meshes.
    pub fn new(device: &wgpu::Device, mesh: &Mesh, clip: &Mesh, output_format: wgpu::TextureFormat) -> Self {
        let stages = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("BoatPass::bind_group_layout"),
            entries: &[uniform_entry(0, stages), uniform_entry(1, stages), uniform_entry(2, stages)],
        });
        let camera = uniform_buffer::<CameraUniform>(device, "BoatPass::camera");
        let light = uniform_buffer::<LightUniform>(device, "BoatPass::light");
        let boat = uniform_buffer::<BoatUniform>(device, "BoatPass::boat");
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("BoatPass::bind_group"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: boat.as_entire_binding() },
            ],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("BoatPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::boat_module().into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("BoatPass::pipeline_layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        // Colour targets and fragment entry point; none for the depth-only clip cap.
        let pipeline = |label: &str, targets: &[Option<wgpu::ColorTargetState>], fs: &str| {
            let color = !targets.is_empty();
            let (vs, stride_attrs) = if color { ("vs_main", &VERTEX_ATTRIBUTES[..]) } else { ("vs_clip", &VERTEX_ATTRIBUTES[..1]) };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: stride_attrs,
                    })],
                },
                primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
                depth_stencil: Some(depth_state(wgpu::CompareFunction::Less, true)),
                multisample: wgpu::MultisampleState::default(),
                fragment: color.then(|| wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        Self {
            scene_pipeline: pipeline("BoatPass::scene_pipeline", &[opaque(SCENE_COLOR_FORMAT), opaque(NORMAL_FORMAT)], "fs_scene"),
            overlay_pipeline: pipeline("BoatPass::overlay_pipeline", &[opaque(output_format)], "fs_main"),
            clip_pipeline: pipeline("BoatPass::clip_pipeline", &[], ""),
            mesh: GpuMesh::new(device, mesh, "BoatPass::mesh"),
            clip: GpuMesh::new(device, clip, "BoatPass::clip"),
            camera,
            light,
            boat,
            bind_group,
        }
    }

    /// Uploads this frame's camera, light and boat placement.
    pub fn prepare(&self, queue: &wgpu::Queue, camera: &CameraUniform, light: &LightUniform, boat: &BoatUniform) {
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(camera));
        queue.write_buffer(&self.light, 0, bytemuck::bytes_of(light));
        queue.write_buffer(&self.boat, 0, bytemuck::bytes_of(boat));
    }

    /// The offscreen scene: clears `color` (Rgba16Float) to transparent black, `normal`
    /// ([`NORMAL_FORMAT`]) to zero and `depth` to far, then draws the boat's colour and its
    /// camera-facing world normals.
    pub fn record_scene(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        color: &wgpu::TextureView,
        normal: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let clear = Some(wgpu::Color::TRANSPARENT);
        self.record(
            encoder,
            "BoatPass::scene",
            &self.scene_pipeline,
            self.mesh.as_ref(),
            &[color_attachment(color, clear), color_attachment(normal, clear)],
            depth_attachment(depth, true),
            timestamps,
        );
    }

    /// Clears `depth` to far and draws the water-clip cap into it.
    pub fn record_clip(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        depth: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        self.record(encoder, "BoatPass::clip", &self.clip_pipeline, self.clip.as_ref(), &[], depth_attachment(depth, true), timestamps);
    }

    /// Draws the boat over the existing `color` (output format), depth-tested
    /// against the water's `depth`.
    pub fn record_overlay(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        color: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        self.record(
            encoder,
            "BoatPass::overlay",
            &self.overlay_pipeline,
            self.mesh.as_ref(),
            &[color_attachment(color, None)],
            depth_attachment(depth, false),
            timestamps,
        );
    }

    #[allow(clippy::too_many_arguments)]
    fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        label: &str,
        pipeline: &wgpu::RenderPipeline,
        mesh: Option<&GpuMesh>,
        colors: &[Option<wgpu::RenderPassColorAttachment<'_>>],
        depth: Option<wgpu::RenderPassDepthStencilAttachment<'_>>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: colors,
            depth_stencil_attachment: depth,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let Some(mesh) = mesh {
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            mesh.draw(&mut pass);
        }
    }
}
