//! Screen-space reflections as a pass of their own (`docs/method.md`, "The trace pass"):
//! the scene depth's min pyramid, then one reflected ray per water pixel (or per 2x2 pixels
//! at [`TraceResolution::Half`], followed by a depth- and normal-aware upsample), traced by
//! the chosen [`TraceMethod`] and validated, into a reflection texture that shading reads.

pub mod pyramid;

use pyramid::{DepthPyramid, DepthPyramidPass};

use crate::passes::{compute_pipeline, storage_entry, texel_view, texture_entry_for, uniform_buffer, uniform_entry};
use crate::settings::{SsrSettings, TraceMethod, TraceResolution};
use crate::targets::Target;
use crate::uniforms::{CameraUniform, SsrUniform};

/// Format of [`SsrTargets::hit`]: hit UV (xy), confidence (z, 0 = miss), hit distance in
/// metres (w). 32-bit so that the UV addresses a texel exactly at any screen size.
pub const HIT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Format of [`SsrTargets::fetches`]: depth or pyramid texels read per pixel.
pub const FETCH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
/// Format of [`HalfTargets::guide`]: the traced pixel's water normal (xyz) and view depth
/// (w, 0 where no water was traced), which the upsample compares against.
pub const GUIDE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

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
}

/// The trace's size-dependent resources: its outputs, the pyramid, and the bind groups over
/// one set of [`SsrInputs`]. Both trace resolutions' are built, so that the setting can
/// change from frame to frame.
pub struct SsrTargets {
    /// Per pixel: hit UV, confidence, hit distance ([`HIT_FORMAT`]).
    pub hit: Target,
    /// Per pixel: fetches made ([`FETCH_FORMAT`]); at half resolution, a quarter of the
    /// fetches of the ray that served the pixel.
    pub fetches: Target,
    /// The scene depth's min pyramid.
    pub pyramid: DepthPyramid,
    /// The half-resolution trace's outputs.
    pub half: HalfTargets,
    size: (u32, u32),
    uniform_group: wgpu::BindGroup,
    /// The trace writing [`Self::hit`] and [`Self::fetches`] directly.
    full_group: wgpu::BindGroup,
    /// The trace writing [`HalfTargets`].
    half_group: wgpu::BindGroup,
    /// The upsample from [`HalfTargets`] into [`Self::hit`] and [`Self::fetches`].
    upsample_group: wgpu::BindGroup,
}

/// What the half-resolution trace writes, one texel per 2x2 pixels (sizes rounded up).
pub struct HalfTargets {
    /// Hit UV, confidence, distance ([`HIT_FORMAT`]).
    pub hit: Target,
    /// Fetches of the ray ([`FETCH_FORMAT`]).
    pub fetches: Target,
    /// The traced pixel's normal and view depth ([`GUIDE_FORMAT`]).
    pub guide: Target,
    size: (u32, u32),
}

/// Where one trace writes.
struct TraceOutputs<'a> {
    hit: &'a wgpu::TextureView,
    fetches: &'a wgpu::TextureView,
    guide: &'a wgpu::TextureView,
}

/// Timestamp writes of the trace's three compute passes.
#[derive(Default)]
pub struct SsrTimestamps<'a> {
    /// The pyramid build.
    pub pyramid: Option<wgpu::ComputePassTimestampWrites<'a>>,
    /// The trace.
    pub trace: Option<wgpu::ComputePassTimestampWrites<'a>>,
    /// The upsample (an empty pass at full resolution, so that its timestamps exist).
    pub upsample: Option<wgpu::ComputePassTimestampWrites<'a>>,
}

/// One compute pipeline per tracing method, named.
struct TracePipelines {
    linear: wgpu::ComputePipeline,
    dda: wgpu::ComputePipeline,
    hiz: wgpu::ComputePipeline,
}

impl TracePipelines {
    fn get(&self, method: TraceMethod) -> &wgpu::ComputePipeline {
        match method {
            TraceMethod::Linear => &self.linear,
            TraceMethod::Dda => &self.dda,
            TraceMethod::HiZ => &self.hiz,
        }
    }
}

/// The depth pyramid and the trace.
pub struct SsrPass {
    camera: wgpu::Buffer,
    settings: wgpu::Buffer,
    uniform_layout: wgpu::BindGroupLayout,
    input_layout: wgpu::BindGroupLayout,
    pipelines: TracePipelines,
    upsample_layout: wgpu::BindGroupLayout,
    upsample: wgpu::ComputePipeline,
    pyramid: DepthPyramidPass,
    no_normal: wgpu::TextureView,
    method: TraceMethod,
    resolution: TraceResolution,
    enabled: bool,
}

const WORKGROUP: u32 = 8;

impl SsrPass {
    /// Builds the pyramid and trace pipelines.
    pub fn new(device: &wgpu::Device) -> Self {
        let compute = wgpu::ShaderStages::COMPUTE;
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("SsrPass::uniform_layout"),
            entries: &[uniform_entry(0, compute), uniform_entry(1, compute), uniform_entry(2, compute)],
        });
        let camera = uniform_buffer::<CameraUniform>(device, "SsrPass::camera");
        let settings = uniform_buffer::<SsrUniform>(device, "SsrPass::settings");
        let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
        let d2 = wgpu::TextureViewDimension::D2;
        let input_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("SsrPass::input_layout"),
            entries: &[
                texture_entry_for(compute, 0, wgpu::TextureSampleType::Depth, d2),
                texture_entry_for(compute, 1, unfilterable, d2),
                pyramid::storage_buffer_entry(2, true),
                texture_entry_for(compute, 3, unfilterable, d2),
                texture_entry_for(compute, 4, unfilterable, d2),
                storage_entry(5, HIT_FORMAT),
                storage_entry(6, FETCH_FORMAT),
                storage_entry(7, GUIDE_FORMAT),
            ],
        });
        let pipeline = |method: TraceMethod| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(&format!("SsrPass::shader_{method}")),
                source: wgpu::ShaderSource::Wgsl(crate::shaders::ssr_trace_module(method).into()),
            });
            compute_pipeline(device, &format!("SsrPass::pipeline_{method}"), &[&uniform_layout, &input_layout], &module, "trace_main")
        };
        let pipelines =
            TracePipelines { linear: pipeline(TraceMethod::Linear), dda: pipeline(TraceMethod::Dda), hiz: pipeline(TraceMethod::HiZ) };
        let upsample_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("SsrPass::upsample_layout"),
            entries: &[
                texture_entry_for(compute, 0, unfilterable, d2),
                texture_entry_for(compute, 1, unfilterable, d2),
                texture_entry_for(compute, 2, unfilterable, d2),
                texture_entry_for(compute, 3, unfilterable, d2),
                texture_entry_for(compute, 4, unfilterable, d2),
                storage_entry(5, HIT_FORMAT),
                storage_entry(6, FETCH_FORMAT),
            ],
        });
        let upsample_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("SsrPass::upsample_shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::ssr_upsample_module().into()),
        });
        let upsample = compute_pipeline(
            device,
            "SsrPass::upsample_pipeline",
            // Group 0 is the trace's: the upsample reads only its camera.
            &[&uniform_layout, &upsample_layout],
            &upsample_module,
            "upsample_main",
        );
        Self {
            camera,
            settings,
            uniform_layout,
            input_layout,
            pipelines,
            upsample_layout,
            upsample,
            pyramid: DepthPyramidPass::new(device),
            // A zero normal: the back-face test's dot product is then 0 and refuses nothing.
            no_normal: texel_view(device, "SsrPass::no_normal", wgpu::TextureFormat::Rgba16Float, wgpu::TextureUsages::empty()),
            method: TraceMethod::default(),
            resolution: TraceResolution::default(),
            enabled: true,
        }
    }

    /// The size-dependent resources over `inputs`, all of `size`; build them again when the
    /// inputs are recreated.
    pub fn targets(&self, device: &wgpu::Device, inputs: &SsrInputs<'_>, size: (u32, u32)) -> SsrTargets {
        let usage = wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC;
        let hit = Target::with_usage(device, "SsrTargets::hit", size, HIT_FORMAT, usage);
        let fetches = Target::with_usage(device, "SsrTargets::fetches", size, FETCH_FORMAT, usage);
        let half_size = (size.0.div_ceil(2), size.1.div_ceil(2));
        let half = HalfTargets {
            hit: Target::with_usage(device, "HalfTargets::hit", half_size, HIT_FORMAT, usage),
            fetches: Target::with_usage(device, "HalfTargets::fetches", half_size, FETCH_FORMAT, usage),
            guide: Target::with_usage(device, "HalfTargets::guide", half_size, GUIDE_FORMAT, usage),
            size: half_size,
        };
        let pyramid = self.pyramid.pyramid(device, inputs.scene_depth, size).expect("sizes are checked against the device limits");
        let uniform_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("SsrTargets::uniform_group"),
            layout: &self.uniform_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.camera.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: self.settings.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: pyramid.layout_buffer.as_entire_binding() },
            ],
        });
        let view = wgpu::BindingResource::TextureView;
        let guide = &half.guide.view;
        let full = TraceOutputs { hit: &hit.view, fetches: &fetches.view, guide };
        let full_group = self.trace_group(device, "SsrTargets::full_group", inputs, &pyramid, full);
        let half_out = TraceOutputs { hit: &half.hit.view, fetches: &half.fetches.view, guide };
        let half_group = self.trace_group(device, "SsrTargets::half_group", inputs, &pyramid, half_out);
        let upsample_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("SsrTargets::upsample_group"),
            layout: &self.upsample_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: view(inputs.surface_position) },
                wgpu::BindGroupEntry { binding: 1, resource: view(inputs.surface_normal) },
                wgpu::BindGroupEntry { binding: 2, resource: view(&half.hit.view) },
                wgpu::BindGroupEntry { binding: 3, resource: view(&half.fetches.view) },
                wgpu::BindGroupEntry { binding: 4, resource: view(&half.guide.view) },
                wgpu::BindGroupEntry { binding: 5, resource: view(&hit.view) },
                wgpu::BindGroupEntry { binding: 6, resource: view(&fetches.view) },
            ],
        });
        SsrTargets { hit, fetches, pyramid, half, size, uniform_group, full_group, half_group, upsample_group }
    }

    /// The trace's inputs and one set of outputs.
    fn trace_group(
        &self,
        device: &wgpu::Device,
        label: &str,
        inputs: &SsrInputs<'_>,
        pyramid: &DepthPyramid,
        out: TraceOutputs<'_>,
    ) -> wgpu::BindGroup {
        let view = wgpu::BindingResource::TextureView;
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &self.input_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: view(inputs.scene_depth) },
                wgpu::BindGroupEntry { binding: 1, resource: view(inputs.scene_normal.unwrap_or(&self.no_normal)) },
                wgpu::BindGroupEntry { binding: 2, resource: pyramid.buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: view(inputs.surface_position) },
                wgpu::BindGroupEntry { binding: 4, resource: view(inputs.surface_normal) },
                wgpu::BindGroupEntry { binding: 5, resource: view(out.hit) },
                wgpu::BindGroupEntry { binding: 6, resource: view(out.fetches) },
                wgpu::BindGroupEntry { binding: 7, resource: view(out.guide) },
            ],
        })
    }

    /// Uploads this frame's camera (for the targets' size) and settings (validated by the
    /// caller).
    pub fn prepare(&mut self, queue: &wgpu::Queue, camera: &CameraUniform, targets: &SsrTargets, settings: &SsrSettings) {
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(camera));
        let uniform = SsrUniform { pyramid_levels: targets.pyramid.levels(), ..SsrUniform::from(settings) };
        queue.write_buffer(&self.settings, 0, bytemuck::bytes_of(&uniform));
        self.method = settings.method;
        self.resolution = settings.resolution;
        self.enabled = settings.enabled;
    }

    /// Records the pyramid (built only for Hi-Z, which alone reads it), the trace and, at half
    /// resolution, the upsample. Passes that have nothing to do are recorded empty when they
    /// carry timestamps, so that every pass is always timed. With SSR off the trace still
    /// clears its outputs, so shading sees misses.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, targets: &SsrTargets, timestamps: SsrTimestamps<'_>) {
        if self.enabled && self.method == TraceMethod::HiZ {
            self.pyramid.record(encoder, &targets.pyramid, timestamps.pyramid);
        } else {
            empty_pass(encoder, "SsrPass::no_pyramid", timestamps.pyramid);
        }
        let half = self.resolution == TraceResolution::Half;
        let (group, size) = if half { (&targets.half_group, targets.half.size) } else { (&targets.full_group, targets.size) };
        let mut pass =
            encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("SsrPass::trace"), timestamp_writes: timestamps.trace });
        pass.set_pipeline(self.pipelines.get(self.method));
        pass.set_bind_group(0, &targets.uniform_group, &[]);
        pass.set_bind_group(1, group, &[]);
        pass.dispatch_workgroups(size.0.div_ceil(WORKGROUP), size.1.div_ceil(WORKGROUP), 1);
        drop(pass);
        if !half {
            empty_pass(encoder, "SsrPass::no_upsample", timestamps.upsample);
            return;
        }
        let mut pass = encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("SsrPass::upsample"), timestamp_writes: timestamps.upsample });
        pass.set_pipeline(&self.upsample);
        pass.set_bind_group(0, &targets.uniform_group, &[]);
        pass.set_bind_group(1, &targets.upsample_group, &[]);
        pass.dispatch_workgroups(targets.size.0.div_ceil(WORKGROUP), targets.size.1.div_ceil(WORKGROUP), 1);
    }
}

/// An empty compute pass carrying `timestamps`, if there are any.
fn empty_pass(encoder: &mut wgpu::CommandEncoder, label: &str, timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>) {
    if let Some(timestamps) = timestamps {
        drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(label), timestamp_writes: Some(timestamps) }));
    }
}
