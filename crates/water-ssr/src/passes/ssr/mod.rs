//! Screen-space reflections as a pass of their own (`docs/method.md`, "The trace pass"):
//! the scene depth's min pyramid, then one reflected ray per water pixel (or per 2x2 pixels
//! at [`TraceResolution::Half`], followed by a depth- and normal-aware upsample), traced by
//! the chosen [`TraceMethod`] and validated, into a reflection texture that shading reads.

pub mod pyramid;

use pyramid::{DepthPyramid, DepthPyramidPass, PyramidLayoutUniform};
use wgpu::util::DeviceExt;

use crate::context::Capabilities;
use crate::passes::{
    color_attachment, depth_attachment, fullscreen_pipeline, opaque, read_only_depth_attachment, texel_view, texture_entry_for,
    uniform_buffer, uniform_entry, untouched, Coverage, DepthReads, WaterRows,
};
use crate::settings::{SsrSettings, TraceMethod, TraceResolution};
use crate::shaders::StorageArray;
use crate::targets::{Target, DEPTH_FORMAT};
use crate::uniforms::{CameraUniform, SsrUniform};

/// Format of [`SsrTargets::hit`]: hit UV (xy), confidence (z, 0 = miss), hit distance in
/// metres (w). 32-bit so that the UV addresses a texel exactly at any screen size.
pub const HIT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Format of [`SsrTargets::fetches`]: depth or pyramid texels read per pixel.
pub const FETCH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
/// Format of [`HalfTargets::guide`]: the traced pixel's water normal (xyz) and view depth
/// (w, 0 where no water was traced), which the upsample compares against.
pub const GUIDE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Format of the upsample's "retrace wanted" target (1 where no blend was right).
pub const RETRACE_WANTED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;

/// The trace's storage buffers (group 1): the depth pyramid and the exact test's mesh. On a
/// device without storage buffers (WebGL2) the layout has none of them and the modules
/// declare them as placeholders ([`crate::shaders::read_only_arrays`]).
pub const STORAGE_ARRAYS: [StorageArray; 4] = [
    StorageArray { name: "pyramid", element: "f32", group: 1, binding: 2 },
    StorageArray { name: "triangle_vertices", element: "f32", group: 1, binding: 6 },
    StorageArray { name: "triangle_indices", element: "u32", group: 1, binding: 7 },
    StorageArray { name: "triangle_neighbours", element: "u32", group: 1, binding: 8 },
];

/// The group and binding of the nearest sampler that reads the scene depth where depth is read
/// as float ([`crate::shaders::depth_reads`]).
pub const DEPTH_SAMPLER: (u32, u32) = (1, 9);

/// What the trace reads; all views have the output's size.
pub struct SsrInputs<'a> {
    /// The scene's depth (`Depth32Float`, standard depth), without the water.
    pub scene_depth: &'a wgpu::TextureView,
    /// The scene's world-space normals facing the camera (any float format, xyz); `None`
    /// turns the back-face test off.
    pub scene_normal: Option<&'a wgpu::TextureView>,
    /// The water's world position (xyz) with w = 1 where there is water; `Rgba32Float`.
    pub surface_position: &'a wgpu::TextureView,
    /// The water's world-space normal (xyz); any float format.
    pub surface_normal: &'a wgpu::TextureView,
    /// The scene's triangles; `None` turns the exact hit test off, as does a device without
    /// storage buffers (their ids are then not bound).
    pub triangles: Option<SceneTriangles<'a>>,
}

/// Bytes of [`TriangleBuffers::model`]: two `mat4x4<f32>`.
pub const PLACEMENT_BYTES: u64 = 128;

/// A mesh's triangles as the exact hit test reads them (`docs/method.md`, "Exact hits").
#[derive(Clone)]
pub struct TriangleBuffers<'a> {
    /// Vertices in [`crate::scene::Vertex`] layout, object space; `STORAGE` usage.
    pub vertices: &'a wgpu::Buffer,
    /// `u32` indices, three per triangle; `STORAGE` usage.
    pub indices: &'a wgpu::Buffer,
    /// Three `u32` per triangle, [`crate::scene::Mesh::triangle_neighbours`]; `STORAGE` usage.
    pub neighbours: &'a wgpu::Buffer,
    /// A [`PLACEMENT_BYTES`] uniform range: the object-to-world matrix, then its inverse
    /// transpose (column-major `mat4x4<f32>` each), as [`crate::uniforms::BoatUniform`] starts.
    pub model: wgpu::BufferBinding<'a>,
}

/// The scene's triangles, for the exact hit test: which one each pixel shows, and the mesh.
#[derive(Clone)]
pub struct SceneTriangles<'a> {
    /// `R32Uint`, of the output's size: 1 + the index of the triangle seen, 0 where none is
    /// known (the test then keeps the thickness test there).
    pub ids: &'a wgpu::TextureView,
    /// The mesh those indices refer to.
    pub buffers: TriangleBuffers<'a>,
}

/// What the full-resolution hit and fetch texels hold where the trace marked no ray
/// ([`SsrPass::record`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Misses {
    /// A miss and no fetches: the targets are cleared first.
    Cleared,
    /// Whatever they held: only the pixels [`SsrPass::hit_mask`] marks are defined.
    Unwritten,
}

/// The trace's size-dependent resources: its outputs, the pyramid, and the bind groups over
/// one set of [`SsrInputs`]. Both trace resolutions' are built, so that the setting can
/// change from frame to frame.
pub struct SsrTargets {
    /// Per pixel: hit UV, confidence, hit distance ([`HIT_FORMAT`]); with
    /// [`Misses::Unwritten`], defined only where [`SsrPass::hit_mask`] is marked.
    pub hit: Target,
    /// Per pixel (defined as [`SsrTargets::hit`] is): fetches made ([`FETCH_FORMAT`]); at half resolution, a quarter of the
    /// fetches of the ray that served the pixel (0 where the pixel's own ray cannot hit, which
    /// the upsample skips) plus those of its retrace.
    pub fetches: Target,
    /// The scene depth's min pyramid; `None` on a device without compute (WebGL2), where
    /// Hi-Z, which alone reads it, is not offered.
    pub pyramid: Option<DepthPyramid>,
    /// Where the pyramid's levels lie ([`PyramidLayoutUniform`]), bound even without one.
    pub(crate) pyramid_layout: wgpu::Buffer,
    /// The half-resolution trace's outputs.
    pub half: HalfTargets,
    /// Depth 0 where a full-resolution pixel has a ray to follow (visible water whose ray
    /// can meet something drawn, [`MethodPipelines::classify`]), 1 elsewhere: the trace (or,
    /// at half resolution, the upsample) is depth-tested against it in the same pass, so that
    /// on a rasteriser that tests depth before shading (llvmpipe) the other pixels never run
    /// its code (`docs/method.md`, "The trace pass"); at half resolution the retrace then
    /// narrows it to the pixels it traces again.
    pub trace_mask: Target,
    /// [`RETRACE_WANTED_FORMAT`]: 1 where the upsample found no blend of the
    /// half-resolution samples right, written by the upsample and read by the retrace's
    /// classification, which narrows [`SsrTargets::trace_mask`] to those pixels.
    pub retrace_wanted: Target,
    uniform_group: wgpu::BindGroup,
    /// What the trace reads, at either resolution.
    input_group: wgpu::BindGroup,
    /// The upsample's own inputs, [`HalfTargets`] (it reads the trace's too).
    upsample_group: wgpu::BindGroup,
    /// [`SsrTargets::retrace_wanted`], for the retrace's classification alone (the upsample
    /// writes it, so it cannot be in the upsample's group).
    retrace_group: wgpu::BindGroup,
}

/// What the half-resolution trace writes, one texel per 2x2 pixels (sizes rounded up).
pub struct HalfTargets {
    /// Hit UV, confidence, distance ([`HIT_FORMAT`]).
    pub hit: Target,
    /// Fetches of the ray ([`FETCH_FORMAT`]).
    pub fetches: Target,
    /// The traced pixel's normal and view depth ([`GUIDE_FORMAT`]).
    pub guide: Target,
    /// Depth 0 where the block's ray may hit ([`MethodPipelines::half_classify`]), 1
    /// elsewhere: the half-resolution [`SsrTargets::trace_mask`].
    pub mask: Target,
}

/// Timestamp writes of the trace's four passes.
#[derive(Default)]
pub struct SsrTimestamps<'a> {
    /// The pyramid build (compute).
    pub pyramid: Option<wgpu::ComputePassTimestampWrites<'a>>,
    /// The passes after the water's surface ([`SsrPass::record_trace`]).
    pub tracing: TraceTimestamps<'a>,
}

/// Timestamps of the passes [`SsrPass::record_trace`] records.
#[derive(Default)]
pub struct TraceTimestamps<'a> {
    /// The trace.
    pub trace: Option<wgpu::RenderPassTimestampWrites<'a>>,
    /// The upsample (an empty pass at full resolution, so that its timestamps exist).
    pub upsample: Option<wgpu::RenderPassTimestampWrites<'a>>,
    /// The retrace of the pixels the upsample marked (empty at full resolution).
    pub retrace: Option<wgpu::RenderPassTimestampWrites<'a>>,
}

/// One method's pipelines: the trace into the full-resolution targets, after the
/// classification that marks where it runs, or into [`HalfTargets`]; the upsample from
/// those, after the same classification, which marks the pixels it cannot blend in
/// [`SsrTargets::retrace_wanted`]; and the full-resolution retrace of those pixels, after a
/// classification that narrows the upsample's mask to them.
struct MethodPipelines {
    /// Writes [`SsrTargets::trace_mask`] (and no colour): the pixels whose ray may hit.
    classify: wgpu::RenderPipeline,
    full: wgpu::RenderPipeline,
    /// Writes [`HalfTargets::mask`]: the blocks whose ray may hit.
    half_classify: wgpu::RenderPipeline,
    /// The guide of the blocks [`MethodPipelines::half_classify`] left unmarked.
    half_guide: wgpu::RenderPipeline,
    half: wgpu::RenderPipeline,
    /// [`MethodPipelines::classify`] in the upsample's pass.
    upsample_classify: wgpu::RenderPipeline,
    upsample: wgpu::RenderPipeline,
    /// Unmarks [`SsrTargets::trace_mask`] where [`SsrTargets::retrace_wanted`] is not set.
    retrace_classify: wgpu::RenderPipeline,
    retrace: wgpu::RenderPipeline,
}

/// The pipeline layouts of the trace's passes.
struct TraceLayouts<'a> {
    /// The trace: groups 0 and 1.
    trace: &'a wgpu::PipelineLayout,
    /// The upsample: the trace's groups and [`HalfTargets`] (group 2).
    upsample: &'a wgpu::PipelineLayout,
    /// The retrace: the upsample's groups and [`SsrTargets::retrace_wanted`] (group 3).
    retrace: &'a wgpu::PipelineLayout,
}

/// The trace pipelines of every tracing method, named; Hi-Z's only with compute.
struct TracePipelines {
    linear: MethodPipelines,
    dda: MethodPipelines,
    hiz: Option<MethodPipelines>,
}

impl TracePipelines {
    /// Every method's pipelines that `capabilities` can run, over `layouts`.
    fn new(device: &wgpu::Device, capabilities: Capabilities, layouts: TraceLayouts<'_>) -> Self {
        let full_targets = [opaque(HIT_FORMAT), opaque(FETCH_FORMAT)];
        // The trace's attachments, left untouched: the classification shares its pass.
        let classify_targets = untouched(&full_targets);
        let half_targets = [opaque(HIT_FORMAT), opaque(FETCH_FORMAT), opaque(GUIDE_FORMAT)];
        let upsample_targets = [opaque(HIT_FORMAT), opaque(FETCH_FORMAT), opaque(RETRACE_WANTED_FORMAT)];
        let upsample_classify_targets = untouched(&upsample_targets);
        let (trace_layout, upsample_layout, retrace_layout) = (layouts.trace, layouts.upsample, layouts.retrace);
        let shader = |label: String, source: String| {
            device
                .create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(&label), source: wgpu::ShaderSource::Wgsl(source.into()) })
        };
        let method = |method: TraceMethod| {
            let trace = shader(format!("SsrPass::shader_{method}"), crate::shaders::ssr_trace_module(method, &capabilities));
            let upsample = shader(format!("SsrPass::upsample_shader_{method}"), crate::shaders::ssr_upsample_module(method, &capabilities));
            let label = |name: &str| format!("SsrPass::pipeline_{method}_{name}");
            MethodPipelines {
                classify: fullscreen_pipeline(
                    device,
                    &label("classify"),
                    trace_layout,
                    &trace,
                    "fs_classify",
                    &classify_targets,
                    Coverage::Marks,
                ),
                full: fullscreen_pipeline(device, &label("full"), trace_layout, &trace, "fs_trace_full", &full_targets, Coverage::Depth),
                half_classify: fullscreen_pipeline(
                    device,
                    &label("half_classify"),
                    trace_layout,
                    &trace,
                    "fs_classify_half",
                    &untouched(&half_targets),
                    Coverage::Marks,
                ),
                half_guide: fullscreen_pipeline(
                    device,
                    &label("half_guide"),
                    trace_layout,
                    &trace,
                    "fs_guide_half",
                    &half_targets,
                    Coverage::Unmarked,
                ),
                half: fullscreen_pipeline(device, &label("half"), trace_layout, &trace, "fs_trace_half", &half_targets, Coverage::Depth),
                upsample_classify: fullscreen_pipeline(
                    device,
                    &label("upsample_classify"),
                    upsample_layout,
                    &upsample,
                    "fs_classify",
                    &upsample_classify_targets,
                    Coverage::Marks,
                ),
                upsample: fullscreen_pipeline(
                    device,
                    &label("upsample"),
                    upsample_layout,
                    &upsample,
                    "fs_upsample",
                    &upsample_targets,
                    Coverage::Depth,
                ),
                retrace_classify: fullscreen_pipeline(
                    device,
                    &label("retrace_classify"),
                    retrace_layout,
                    &upsample,
                    "fs_retrace_classify",
                    &classify_targets,
                    Coverage::Unmarks,
                ),
                retrace: fullscreen_pipeline(
                    device,
                    &label("retrace"),
                    retrace_layout,
                    &upsample,
                    "fs_retrace",
                    &full_targets,
                    Coverage::Depth,
                ),
            }
        };
        Self {
            linear: method(TraceMethod::Linear),
            dda: method(TraceMethod::Dda),
            hiz: capabilities.check_method(TraceMethod::HiZ).is_ok().then(|| method(TraceMethod::HiZ)),
        }
    }

    /// `None` for a method the device cannot run.
    fn get(&self, method: TraceMethod) -> Option<&MethodPipelines> {
        match method {
            TraceMethod::Linear => Some(&self.linear),
            TraceMethod::Dda => Some(&self.dda),
            TraceMethod::HiZ => self.hiz.as_ref(),
        }
    }
}

/// The depth pyramid and the trace.
pub struct SsrPass {
    depth: DepthReads,
    camera: wgpu::Buffer,
    settings: wgpu::Buffer,
    uniform_layout: wgpu::BindGroupLayout,
    input_layout: wgpu::BindGroupLayout,
    pipelines: TracePipelines,
    upsample_layout: wgpu::BindGroupLayout,
    retrace_layout: wgpu::BindGroupLayout,
    /// `None` without compute.
    pyramid: Option<DepthPyramidPass>,
    no_normal: wgpu::TextureView,
    no_triangles: NoTriangles,
    method: TraceMethod,
    resolution: TraceResolution,
    enabled: bool,
    /// The rows that can show water this frame ([`Self::prepare`]).
    rows: WaterRows,
}

impl SsrPass {
    /// After [`Self::record`], a mask marked (depth 0) on every pixel whose hit texel the
    /// trace may have written and on no other (depth 1): the full-resolution trace's mask.
    /// `None` at half resolution, where the retrace narrows the mask to the pixels it traced
    /// again.
    pub fn hit_mask<'a>(&self, targets: &'a SsrTargets) -> Option<&'a wgpu::TextureView> {
        (!self.traces_at_half()).then_some(&targets.trace_mask.view)
    }

    /// Whether [`Self::record`] traces at half resolution: set so and able to trace at all.
    fn traces_at_half(&self) -> bool {
        self.resolution == TraceResolution::Half && self.pipelines.get(self.method).is_some()
    }

    /// The zero normal texel bound where a scene gives no normals (nothing is refused as a
    /// back face); the water's shading binds the same one.
    pub(crate) fn no_normal(&self) -> &wgpu::TextureView {
        &self.no_normal
    }

    /// Builds the pyramid and trace pipelines; without compute and storage buffers (WebGL2,
    /// [`Capabilities::compute`]) no pyramid and no Hi-Z, and layouts without storage buffers.
    pub fn new(device: &wgpu::Device) -> Self {
        let capabilities = Capabilities::of(device);
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("SsrPass::uniform_layout"),
            entries: &[uniform_entry(0, fragment), uniform_entry(1, fragment), uniform_entry(2, fragment), uniform_entry(3, fragment)],
        });
        let camera = uniform_buffer::<CameraUniform>(device, "SsrPass::camera");
        let settings = uniform_buffer::<SsrUniform>(device, "SsrPass::settings");
        let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
        let d2 = wgpu::TextureViewDimension::D2;
        let depth = DepthReads::new(device, "SsrPass::depth_sampler", DEPTH_SAMPLER.1, fragment);
        let mut inputs = vec![
            texture_entry_for(fragment, 0, depth.sample_type(), d2),
            texture_entry_for(fragment, 1, unfilterable, d2),
            texture_entry_for(fragment, 3, unfilterable, d2),
            texture_entry_for(fragment, 4, unfilterable, d2),
            texture_entry_for(fragment, 5, wgpu::TextureSampleType::Uint, d2),
        ];
        inputs.extend(depth.layout_entry());
        if capabilities.compute {
            inputs.extend(STORAGE_ARRAYS.iter().map(|a| pyramid::storage_buffer_entry(a.binding, fragment, true)));
        }
        let input_layout =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("SsrPass::input_layout"), entries: &inputs });
        let layout = |label: &str, groups: &[&wgpu::BindGroupLayout]| {
            let groups: Vec<Option<&wgpu::BindGroupLayout>> = groups.iter().copied().map(Some).collect();
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &groups,
                immediate_size: 0,
            })
        };
        let upsample_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("SsrPass::upsample_layout"),
            entries: &[
                texture_entry_for(fragment, 0, unfilterable, d2),
                texture_entry_for(fragment, 1, unfilterable, d2),
                texture_entry_for(fragment, 2, unfilterable, d2),
            ],
        });
        let retrace_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("SsrPass::retrace_layout"),
            entries: &[texture_entry_for(fragment, 0, unfilterable, d2)],
        });
        let groups = [&uniform_layout, &input_layout, &upsample_layout, &retrace_layout];
        let layouts = TraceLayouts {
            trace: &layout("SsrPass::trace_layout", &groups[..2]),
            upsample: &layout("SsrPass::upsample_pipeline_layout", &groups[..3]),
            retrace: &layout("SsrPass::retrace_pipeline_layout", &groups),
        };
        let pipelines = TracePipelines::new(device, capabilities, layouts);
        Self {
            depth,
            camera,
            settings,
            uniform_layout,
            input_layout,
            pipelines,
            upsample_layout,
            retrace_layout,
            pyramid: capabilities.compute.then(|| DepthPyramidPass::new(device)),
            // A zero normal: the back-face test's dot product is then 0 and refuses nothing.
            no_normal: texel_view(device, "SsrPass::no_normal", wgpu::TextureFormat::Rgba16Float, wgpu::TextureUsages::empty()),
            no_triangles: NoTriangles::new(device, capabilities.compute),
            method: TraceMethod::default(),
            resolution: TraceResolution::default(),
            enabled: true,
            rows: WaterRows::default(),
        }
    }

    /// The size-dependent resources over `inputs`, all of `size`; build them again when the
    /// inputs are recreated.
    pub fn targets(&self, device: &wgpu::Device, inputs: &SsrInputs<'_>, size: (u32, u32)) -> SsrTargets {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC;
        let hit = Target::with_usage(device, "SsrTargets::hit", size, HIT_FORMAT, usage);
        let fetches = Target::with_usage(device, "SsrTargets::fetches", size, FETCH_FORMAT, usage);
        let half_size = (size.0.div_ceil(2), size.1.div_ceil(2));
        let half = HalfTargets {
            hit: Target::with_usage(device, "HalfTargets::hit", half_size, HIT_FORMAT, usage),
            fetches: Target::with_usage(device, "HalfTargets::fetches", half_size, FETCH_FORMAT, usage),
            guide: Target::with_usage(device, "HalfTargets::guide", half_size, GUIDE_FORMAT, usage),
            mask: Target::with_usage(device, "HalfTargets::mask", half_size, DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT),
        };
        let mask = |label| Target::with_usage(device, label, size, DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let wanted_usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
        let retrace_wanted = Target::with_usage(device, "SsrTargets::retrace_wanted", size, RETRACE_WANTED_FORMAT, wanted_usage);
        let trace_mask = mask("SsrTargets::trace_mask");
        const CHECKED: &str = "sizes are checked against the device limits";
        let pyramid = self.pyramid.as_ref().map(|p| p.pyramid(device, inputs.scene_depth, size).expect(CHECKED));
        let pyramid_layout = match &pyramid {
            Some(p) => p.layout_buffer.clone(),
            None => device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("SsrTargets::pyramid_layout"),
                contents: bytemuck::bytes_of(&PyramidLayoutUniform::new(size).expect(CHECKED)),
                usage: wgpu::BufferUsages::UNIFORM,
            }),
        };
        let none = &self.no_triangles;
        // Without storage buffers nothing can read the mesh: no ids, so the exact test never runs.
        let triangles = inputs.triangles.as_ref().filter(|_| self.pyramid.is_some());
        let (ids, model) = match triangles {
            Some(t) => (t.ids, t.buffers.model.clone()),
            None => (&none.ids, none.model.as_entire_buffer_binding()),
        };
        let uniform_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("SsrTargets::uniform_group"),
            layout: &self.uniform_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.camera.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: self.settings.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: pyramid_layout.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::Buffer(model) },
            ],
        });
        let view = wgpu::BindingResource::TextureView;
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: view(inputs.scene_depth) },
            wgpu::BindGroupEntry { binding: 1, resource: view(inputs.scene_normal.unwrap_or(&self.no_normal)) },
            wgpu::BindGroupEntry { binding: 3, resource: view(inputs.surface_position) },
            wgpu::BindGroupEntry { binding: 4, resource: view(inputs.surface_normal) },
            wgpu::BindGroupEntry { binding: 5, resource: view(ids) },
        ];
        entries.extend(self.depth.group_entry());
        if let (Some(pyramid), Some(placeholder)) = (&pyramid, &none.buffer) {
            let (vertices, indices, neighbours) = match triangles {
                Some(t) => (t.buffers.vertices, t.buffers.indices, t.buffers.neighbours),
                None => (placeholder, placeholder, placeholder),
            };
            // In STORAGE_ARRAYS's order.
            let buffers = [&pyramid.buffer, vertices, indices, neighbours];
            entries.extend(
                STORAGE_ARRAYS
                    .iter()
                    .zip(buffers)
                    .map(|(a, b)| wgpu::BindGroupEntry { binding: a.binding, resource: b.as_entire_binding() }),
            );
        }
        let input_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("SsrTargets::input_group"),
            layout: &self.input_layout,
            entries: &entries,
        });
        let upsample_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("SsrTargets::upsample_group"),
            layout: &self.upsample_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: view(&half.hit.view) },
                wgpu::BindGroupEntry { binding: 1, resource: view(&half.fetches.view) },
                wgpu::BindGroupEntry { binding: 2, resource: view(&half.guide.view) },
            ],
        });
        let retrace_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("SsrTargets::retrace_group"),
            layout: &self.retrace_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: view(&retrace_wanted.view) }],
        });
        SsrTargets {
            hit,
            fetches,
            pyramid,
            pyramid_layout,
            half,
            trace_mask,
            retrace_wanted,
            uniform_group,
            input_group,
            upsample_group,
            retrace_group,
        }
    }

    /// Uploads this frame's camera (for the targets' size) and settings (validated by the
    /// caller), with the scene's far bound if known ([`crate::passes::WaterFrame::scene_far`]);
    /// the passes are scissored to `rows`.
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        camera: &CameraUniform,
        targets: &SsrTargets,
        (settings, scene_far): (&SsrSettings, Option<f32>),
        rows: WaterRows,
    ) {
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(camera));
        let uniform = SsrUniform {
            pyramid_levels: targets.pyramid.as_ref().map_or(0, DepthPyramid::levels),
            scene_far: scene_far.filter(|d| d.is_finite() && *d > 0.0).unwrap_or(0.0),
            ..SsrUniform::from(settings)
        };
        queue.write_buffer(&self.settings, 0, bytemuck::bytes_of(&uniform));
        self.method = settings.method;
        self.resolution = settings.resolution;
        self.rows = rows;
        self.enabled = settings.enabled;
    }

    /// Records the pyramid (built only for Hi-Z, which alone reads it), the trace and, at half
    /// resolution, the upsample and the retrace. Passes that have nothing to do are recorded empty when they
    /// carry timestamps, so that every pass is always timed. With SSR off the trace still
    /// clears its outputs, so shading sees misses; so does a method the device cannot run
    /// (Hi-Z without compute, which [`crate::Renderer`] refuses). The trace and the
    /// upsample run only where a classification, drawn first in the same pass, found a ray to
    /// follow ([`SsrTargets::trace_mask`], [`HalfTargets::mask`]), the retrace only where the
    /// upsample asked for it ([`SsrTargets::retrace_wanted`]).
    ///
    /// With `misses` [`Misses::Unwritten`] and a mask from [`Self::hit_mask`], the
    /// full-resolution hit and fetch texels of the pixels the mask leaves unmarked are not
    /// cleared: they keep whatever they held, for a reader that reads only the marked ones
    /// (clearing them cost about 2.5 ms a frame at 1280x720 on llvmpipe).
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, targets: &SsrTargets, timestamps: SsrTimestamps<'_>, misses: Misses) {
        self.record_pyramid(encoder, targets, timestamps.pyramid);
        self.record_trace(encoder, targets, timestamps.tracing, misses);
    }

    /// Records the pyramid alone (built only for Hi-Z; an empty pass carrying the timestamps
    /// otherwise): it reads only the scene's depth, so it may come before the water's
    /// surface, as [`crate::passes::WaterPass`] records it.
    pub fn record_pyramid(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &SsrTargets,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        match (&self.pyramid, &targets.pyramid) {
            (Some(pass), Some(pyramid)) if self.enabled && self.method == TraceMethod::HiZ => {
                pass.record(encoder, pyramid, timestamps);
            }
            (Some(_), _) => {
                if let Some(timestamps) = timestamps {
                    drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("SsrPass::no_pyramid"),
                        timestamp_writes: Some(timestamps),
                    }));
                }
            }
            // No compute passes at all: an empty render pass carries the timestamps.
            (None, _) => {
                if let Some(t) = timestamps {
                    let timestamps = wgpu::RenderPassTimestampWrites {
                        query_set: t.query_set,
                        beginning_of_pass_write_index: t.beginning_of_pass_write_index,
                        end_of_pass_write_index: t.end_of_pass_write_index,
                    };
                    fullscreen_pass(
                        encoder,
                        "SsrPass::no_pyramid",
                        &[],
                        Some(Depth::Test(&targets.trace_mask.view)),
                        None,
                        Some(timestamps),
                    );
                }
            }
        }
    }

    /// Records the trace and, at half resolution, the upsample and the retrace, after
    /// [`Self::record_pyramid`] and the water's surface ([`Self::record`]).
    pub fn record_trace(&self, encoder: &mut wgpu::CommandEncoder, targets: &SsrTargets, timestamps: TraceTimestamps<'_>, misses: Misses) {
        let pipelines = self.pipelines.get(self.method);
        let half = self.traces_at_half();
        let clear = Some(wgpu::Color::TRANSPARENT);
        let (hit, fetches) = if half { (&targets.half.hit, &targets.half.fetches) } else { (&targets.hit, &targets.fetches) };
        let hit_clear = if half || misses == Misses::Cleared { clear } else { None };
        let mut attachments = vec![color_attachment(&hit.view, hit_clear), color_attachment(&fetches.view, hit_clear)];
        if half {
            attachments.push(color_attachment(&targets.half.guide.view, clear));
        }
        let groups = [&targets.uniform_group, &targets.input_group];
        let trace = pipelines.map(|p| if half { vec![&p.half_classify, &p.half_guide, &p.half] } else { vec![&p.classify, &p.full] });
        let rows = if half { self.rows.halved() } else { self.rows };
        let draw = trace.as_deref().map(|t| Draw { pipelines: t, groups: &groups, rows });
        let mask = if half { &targets.half.mask } else { &targets.trace_mask };
        let depth = Some(Depth::Clear(&mask.view));
        fullscreen_pass(encoder, "SsrPass::trace", &attachments, depth, draw, timestamps.trace);
        if let (true, Some(pipelines)) = (half, pipelines) {
            let groups = [&targets.uniform_group, &targets.input_group, &targets.upsample_group, &targets.retrace_group];
            let attachments = [
                color_attachment(&targets.hit.view, clear),
                color_attachment(&targets.fetches.view, clear),
                color_attachment(&targets.retrace_wanted.view, clear),
            ];
            let mask = Some(Depth::Clear(&targets.trace_mask.view));
            let rows = self.rows;
            let upsample_pipelines = [&pipelines.upsample_classify, &pipelines.upsample];
            let upsample = Some(Draw { pipelines: &upsample_pipelines, groups: &groups[..3], rows });
            fullscreen_pass(encoder, "SsrPass::upsample", &attachments, mask, upsample, timestamps.upsample);
            let attachments = [color_attachment(&targets.hit.view, None), color_attachment(&targets.fetches.view, None)];
            let mask = Some(Depth::Narrow(&targets.trace_mask.view));
            let retrace_pipelines = [&pipelines.retrace_classify, &pipelines.retrace];
            let retrace = Some(Draw { pipelines: &retrace_pipelines, groups: &groups, rows });
            fullscreen_pass(encoder, "SsrPass::retrace", &attachments, mask, retrace, timestamps.retrace);
            return;
        }
        // Nothing to upsample: passes that only keep the guide, for the timestamps.
        for (label, timestamps) in [("SsrPass::no_upsample", timestamps.upsample), ("SsrPass::no_retrace", timestamps.retrace)] {
            if timestamps.is_some() {
                let attachments = [color_attachment(&targets.half.guide.view, None)];
                fullscreen_pass(encoder, label, &attachments, None, None, timestamps);
            }
        }
    }
}

/// What the trace binds when it is given no [`SceneTriangles`]: ids of zero ("unknown"
/// everywhere), so the exact test never runs, over placeholder buffers (no storage buffer
/// without `storage`).
struct NoTriangles {
    ids: wgpu::TextureView,
    buffer: Option<wgpu::Buffer>,
    model: wgpu::Buffer,
}

impl NoTriangles {
    fn new(device: &wgpu::Device, storage: bool) -> Self {
        let buffer = |label: &str, size, usage| {
            device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage, mapped_at_creation: false })
        };
        Self {
            // Textures are created zeroed.
            ids: texel_view(device, "SsrPass::no_triangle_ids", crate::targets::TRIANGLE_FORMAT, wgpu::TextureUsages::empty()),
            buffer: storage.then(|| buffer("SsrPass::no_triangles", 64, wgpu::BufferUsages::STORAGE)),
            model: buffer("SsrPass::no_triangles_model", PLACEMENT_BYTES, wgpu::BufferUsages::UNIFORM),
        }
    }
}

/// The depth attachment of a full-screen pass.
enum Depth<'a> {
    /// Read only, for a [`Coverage::Depth`] pipeline.
    Test(&'a wgpu::TextureView),
    /// Cleared to the far plane and written, for a [`Coverage::Marks`] pipeline followed by
    /// [`Coverage::Depth`] ones in the same pass.
    Clear(&'a wgpu::TextureView),
    /// Loaded and written, for a [`Coverage::Unmarks`] pipeline followed by
    /// [`Coverage::Depth`] ones in the same pass.
    Narrow(&'a wgpu::TextureView),
}

/// What a full-screen pass draws: the triangle with each pipeline in turn, over the bind
/// groups (group 0 first), on the rows that can show water.
struct Draw<'a> {
    pipelines: &'a [&'a wgpu::RenderPipeline],
    groups: &'a [&'a wgpu::BindGroup],
    rows: WaterRows,
}

/// A render pass over `attachments` and `depth` that makes `draw`, or draws nothing.
fn fullscreen_pass(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    attachments: &[Option<wgpu::RenderPassColorAttachment<'_>>],
    depth: Option<Depth<'_>>,
    draw: Option<Draw<'_>>,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: attachments,
        depth_stencil_attachment: depth.and_then(|d| match d {
            Depth::Test(view) => read_only_depth_attachment(view),
            Depth::Clear(view) => depth_attachment(view, true),
            Depth::Narrow(view) => depth_attachment(view, false),
        }),
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    if let Some(draw) = draw {
        draw.rows.scissor(&mut pass);
        for (index, group) in draw.groups.iter().enumerate() {
            pass.set_bind_group(index as u32, *group, &[]);
        }
        for pipeline in draw.pipelines {
            pass.set_pipeline(pipeline);
            pass.draw(0..3, 0..1);
        }
    }
}
