//! The boat: drawn into the offscreen scene target with its normals, as the water-clip cap,
//! and over the water into the final image (`docs/method.md`, "Passes"). Each textured part
//! is one draw with its texture's bind group; untextured parts share a 1 x 1 white texture,
//! so the built-in boat stays one draw.

use wgpu::util::DeviceExt;

use super::{color_attachment, depth_attachment, depth_state, opaque, sampler_entry, texture_entry, uniform_buffer, uniform_entry};
use crate::passes::ssr::TriangleBuffers;
use crate::scene::{BoatTexture, Mesh, MeshDraw, TextureImage, Vertex, Wrap};
use crate::targets::{NORMAL_FORMAT, SCENE_COLOR_FORMAT, TRIANGLE_FORMAT};
use crate::uniforms::{BoatUniform, CameraUniform, LightUniform};

// The exact hit test binds the boat uniform's first PLACEMENT_BYTES as its placement: `model`
// and `normal_model` must come first.
const _: () = assert!(std::mem::offset_of!(BoatUniform, mirror) as u64 == crate::passes::ssr::PLACEMENT_BYTES);

/// What base-colour textures are stored as: the shader reads linear values, the hardware
/// decodes sRGB before it filters, as the reference does.
const TEXTURE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
    draws: Vec<MeshDraw>,
    /// [`Mesh::triangle_neighbours`], for the trace's exact test (the boat's mesh only).
    neighbours: Option<wgpu::Buffer>,
}

impl GpuMesh {
    /// `extra` usages are added to both buffers (the boat's are also the trace's storage).
    fn new(device: &wgpu::Device, mesh: &Mesh, label: &str, extra: wgpu::BufferUsages) -> Option<Self> {
        if mesh.indices.is_empty() {
            return None;
        }
        let init = |suffix: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(&format!("{label}_{suffix}")), contents, usage })
        };
        Some(Self {
            vertices: init("vertices", bytemuck::cast_slice(&mesh.vertices), wgpu::BufferUsages::VERTEX | extra),
            indices: init("indices", bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX | extra),
            count: mesh.indices.len() as u32,
            draws: mesh.draws(),
            neighbours: extra
                .contains(wgpu::BufferUsages::STORAGE)
                .then(|| init("neighbours", bytemuck::cast_slice(&mesh.triangle_neighbours()), wgpu::BufferUsages::STORAGE)),
        })
    }

    /// Every triangle in one draw: the depth-only cap, whose pipeline reads no texture.
    fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.bind(pass);
        pass.draw_indexed(0..self.count, 0, 0..1);
    }

    /// One draw per part, each with its texture's bind group (group 1). The instance index
    /// is the part's first triangle, from which the scene pass numbers its triangles.
    fn draw_textured(&self, pass: &mut wgpu::RenderPass<'_>, textures: &BoatTextures) {
        self.bind(pass);
        for draw in &self.draws {
            pass.set_bind_group(1, textures.group(draw.texture), &[]);
            let first_triangle = draw.indices.start / 3;
            pass.draw_indexed(draw.indices.clone(), 0, first_triangle..first_triangle + 1);
        }
    }

    fn bind(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
    }
}

fn address_mode(wrap: Wrap) -> wgpu::AddressMode {
    match wrap {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::Clamp => wgpu::AddressMode::ClampToEdge,
        Wrap::Mirror => wgpu::AddressMode::MirrorRepeat,
    }
}

/// The mesh's base-colour textures on the GPU, one bind group each (texture and sampler),
/// and the white one for untextured parts.
struct BoatTextures {
    white: wgpu::BindGroup,
    textures: Vec<wgpu::BindGroup>,
}

impl BoatTextures {
    fn new(device: &wgpu::Device, queue: &wgpu::Queue, layout: &wgpu::BindGroupLayout, textures: &[BoatTexture]) -> Self {
        let white = BoatTexture { image: TextureImage::white().into(), wrap: [Wrap::Clamp; 2] };
        Self {
            white: Self::upload(device, queue, layout, &white, "BoatPass::white_texture"),
            textures: textures
                .iter()
                .enumerate()
                .map(|(i, t)| Self::upload(device, queue, layout, t, &format!("BoatPass::textures[{i}]")))
                .collect(),
        }
    }

    /// The bind group of texture `index` of the mesh; the white one for `None`.
    fn group(&self, index: Option<usize>) -> &wgpu::BindGroup {
        index.and_then(|i| self.textures.get(i)).unwrap_or(&self.white)
    }

    /// Uploads `texture`'s mip chain (generated on the CPU), dropping the top levels that
    /// exceed the device's largest 2D texture (the loaders' pixel limits allow a 16384 x 1024
    /// image, over the 8192 that WebGPU guarantees), and makes its sampler and bind group.
    fn upload(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        texture: &BoatTexture,
        label: &str,
    ) -> wgpu::BindGroup {
        let max = device.limits().max_texture_dimension_2d;
        let levels: Vec<TextureImage> = texture.image.mip_chain().into_iter().skip_while(|l| l.width() > max || l.height() > max).collect();
        let base = &levels[0];
        let data: Vec<u8> = levels.iter().flat_map(|l| l.texels().iter().flatten().copied()).collect();
        let gpu = device.create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width: base.width(), height: base.height(), depth_or_array_layers: 1 },
                mip_level_count: levels.len() as u32,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: TEXTURE_FORMAT,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::MipMajor,
            &data,
        );
        let view = gpu.create_view(&wgpu::TextureViewDescriptor { label: Some(&format!("{label}::view")), ..Default::default() });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some(&format!("{label}::sampler")),
            address_mode_u: address_mode(texture.wrap[0]),
            address_mode_v: address_mode(texture.wrap[1]),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(&format!("{label}::bind_group")),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
            ],
        })
    }
}

/// Draws a triangle mesh with Blinn-Phong lighting; also its water-clip cap, depth only.
pub struct BoatPass {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    camera: wgpu::Buffer,
    light: wgpu::Buffer,
    boat: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    scene_pipeline: wgpu::RenderPipeline,
    clip_pipeline: wgpu::RenderPipeline,
    mesh: Option<GpuMesh>,
    clip: Option<GpuMesh>,
    /// The boat mesh's [`Mesh::sharp_edges`], for the planar probe.
    edges: Option<EdgeBuffer>,
    textures: BoatTextures,
}

/// An index buffer of a line list over the boat mesh's vertices.
struct EdgeBuffer {
    indices: wgpu::Buffer,
    count: u32,
}

impl EdgeBuffer {
    /// [`Mesh::sharp_edges`] of `mesh`; `None` for a mesh without any.
    fn new(device: &wgpu::Device, mesh: &Mesh) -> Option<Self> {
        let edges = mesh.sharp_edges();
        (!edges.is_empty()).then(|| Self {
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("BoatPass::edges"),
                contents: bytemuck::cast_slice(&edges),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: edges.len() as u32,
        })
    }
}

/// The boat mesh's extra usage: the trace's storage buffers, where the device has them.
fn storage_usage(capabilities: crate::context::Capabilities) -> wgpu::BufferUsages {
    if capabilities.compute {
        wgpu::BufferUsages::STORAGE
    } else {
        wgpu::BufferUsages::empty()
    }
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x2];

impl BoatPass {
    /// Pipelines for the scene target and the clip cap, buffers for the meshes and the boat's
    /// textures (uploaded through `queue`).
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, mesh: &Mesh, clip: &Mesh) -> Self {
        let stages = wgpu::ShaderStages::VERTEX_FRAGMENT;
        // Triangle ids serve only the exact test, which reads the mesh from storage buffers.
        let capabilities = crate::context::Capabilities::of(device);
        let triangle_ids = capabilities.exact_hits();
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
            source: wgpu::ShaderSource::Wgsl(crate::shaders::boat_module(triangle_ids).into()),
        });
        let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("BoatPass::texture_layout"),
            entries: &[
                texture_entry(0, wgpu::TextureSampleType::Float { filterable: true }, wgpu::TextureViewDimension::D2),
                sampler_entry(1),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("BoatPass::pipeline_layout"),
            bind_group_layouts: &[Some(&layout), Some(&texture_layout)],
            immediate_size: 0,
        });
        // The depth-only cap reads no texture: its layout has no group 1 to bind.
        let clip_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("BoatPass::clip_layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        // Colour targets and fragment entry point; none for the depth-only clip cap.
        let pipeline = |label: &str, targets: &[Option<wgpu::ColorTargetState>], fs: &str| {
            let color = !targets.is_empty();
            let (vs, stride_attrs) = if color { ("vs_main", &VERTEX_ATTRIBUTES[..]) } else { ("vs_clip", &VERTEX_ATTRIBUTES[..1]) };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(if color { &pipeline_layout } else { &clip_layout }),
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
            scene_pipeline: pipeline(
                "BoatPass::scene_pipeline",
                &[opaque(SCENE_COLOR_FORMAT), opaque(NORMAL_FORMAT), opaque(TRIANGLE_FORMAT)],
                "fs_scene",
            ),
            clip_pipeline: pipeline("BoatPass::clip_pipeline", &[], ""),
            mesh: GpuMesh::new(device, mesh, "BoatPass::mesh", storage_usage(capabilities)),
            clip: GpuMesh::new(device, clip, "BoatPass::clip", wgpu::BufferUsages::empty()),
            edges: EdgeBuffer::new(device, mesh),
            textures: BoatTextures::new(device, queue, &texture_layout, &mesh.textures),
            camera,
            light,
            boat,
            bind_group,
            layout,
            pipeline_layout,
        }
    }

    /// The layout of group 0 (camera, light, boat uniforms), for passes that draw the boat
    /// with uniforms of their own ([`super::PlanarProbePass`]).
    pub(crate) fn uniform_layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    /// The layout of the boat's colour pipelines: group 0 and the texture group 1.
    pub(crate) fn pipeline_layout(&self) -> &wgpu::PipelineLayout {
        &self.pipeline_layout
    }

    /// The vertex buffer layout of `boat.wgsl`'s `vs_main`.
    pub(crate) fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
        wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &VERTEX_ATTRIBUTES,
        }
    }

    /// Draws the boat's parts with their textures into `pass`, whose pipeline and group 0
    /// the caller has set.
    pub(crate) fn draw_textured(&self, pass: &mut wgpu::RenderPass<'_>) {
        if let Some(mesh) = &self.mesh {
            mesh.draw_textured(pass, &self.textures);
        }
    }

    /// Draws the boat's sharp edges ([`Mesh::sharp_edges`]) into `pass`, whose pipeline (a
    /// line list over [`Self::vertex_layout`]) and group 0 the caller has set.
    pub(crate) fn draw_edges(&self, pass: &mut wgpu::RenderPass<'_>) {
        if let (Some(mesh), Some(edges)) = (&self.mesh, &self.edges) {
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(edges.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..edges.count, 0, 0..1);
        }
    }

    /// Uploads this frame's camera, light and boat placement.
    pub fn prepare(&self, queue: &wgpu::Queue, camera: &CameraUniform, light: &LightUniform, boat: &BoatUniform) {
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(camera));
        queue.write_buffer(&self.light, 0, bytemuck::bytes_of(light));
        queue.write_buffer(&self.boat, 0, bytemuck::bytes_of(boat));
    }

    /// What the trace's exact hit test reads of the boat: its vertex, index and neighbour
    /// buffers and the uniform that starts with its placement (`model`, `normal_model`); `None`
    /// without a mesh, or on a device without storage buffers (WebGL2).
    pub fn triangles(&self) -> Option<TriangleBuffers<'_>> {
        let mesh = self.mesh.as_ref()?;
        Some(TriangleBuffers {
            vertices: &mesh.vertices,
            indices: &mesh.indices,
            neighbours: mesh.neighbours.as_ref()?,
            model: wgpu::BufferBinding {
                buffer: &self.boat,
                offset: 0,
                size: std::num::NonZeroU64::new(crate::passes::ssr::PLACEMENT_BYTES),
            },
        })
    }

    /// The offscreen scene: clears `color` (Rgba16Float) to transparent black, `normal`
    /// ([`NORMAL_FORMAT`]) and `triangle` ([`TRIANGLE_FORMAT`]) to zero and `depth` to far,
    /// then draws the boat's colour, its camera-facing world normals and 1 + the index of
    /// the triangle seen (0 when the device cannot number them).
    pub fn record_scene(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        color: &wgpu::TextureView,
        normal: &wgpu::TextureView,
        triangle: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let clear = Some(wgpu::Color::TRANSPARENT);
        self.record(
            encoder,
            "BoatPass::scene",
            &self.scene_pipeline,
            self.mesh.as_ref(),
            &[color_attachment(color, clear), color_attachment(normal, clear), color_attachment(triangle, clear)],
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
            // Only the clip cap has no colour target, and its layout has no texture group.
            if colors.is_empty() {
                mesh.draw(&mut pass);
            } else {
                mesh.draw_textured(&mut pass, &self.textures);
            }
        }
    }
}
