//! Debug views: the renderer's intermediate data drawn as an image (reflection layer, hit
//! mask, coverage, fetch heat map, hit distance, depth, normals), for viewers and tests.
//!
//! The pass reads a [`Renderer`]'s final colour and its targets; views that need the water pass's trace data need a renderer made with
//! `debug_outputs` ([`DebugView::needs_debug_outputs`]) and show the dimmed scene otherwise.
//! It draws one triangle covering the current viewport of a caller's render pass, so a
//! viewer can place it anywhere and split the screen with scissor rectangles.

use bytemuck::{Pod, Zeroable};

use super::{linear_sampler, sampler_entry, texture_entry, uniform_buffer, uniform_entry, DepthReads};
use crate::camera::Camera;
use crate::renderer::Renderer;
use crate::settings::SsrSettings;
use crate::targets::DEBUG_FORMAT;

/// What the debug pass shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DebugView {
    /// The final image, unchanged.
    #[default]
    Final,
    /// The SSR colour alone on visible water (premultiplied by coverage; misses are black).
    Reflection,
    /// Visible water where the ray hit something (green) or missed (red).
    HitMask,
    /// Coverage of the reflected colour, 0 (sky) to 1 (fully the hit surface), as grey.
    Coverage,
    /// Depth fetches per water pixel, from none (dark blue) to the march's maximum (red).
    FetchHeat,
    /// Distance along the reflected ray to the hit, up to the march's reach; misses black.
    HitDistance,
    /// Distance from the eye on a log scale, 1 m white to the far plane black; sky black.
    Depth,
    /// World-space normals of what the image shows (`n * 0.5 + 0.5`; up is green): the
    /// water's analytic wave normal and the scene's camera-facing normal, from their
    /// targets; sky black.
    Normals,
    /// One level of the scene depth's min pyramid (the Hi-Z input), log scale like
    /// [`DebugView::Depth`]; [`DebugViewFrame::pyramid_level`] picks the level.
    Pyramid,
    /// The planar probe of the fallback: the boat mirrored about the water plane through the
    /// widened frustum (its margin included, so the view is the whole probe, squeezed), over
    /// black; all black with the fallback off.
    Probe,
}

impl DebugView {
    /// Every view, in menu order.
    pub const ALL: [DebugView; 10] = [
        DebugView::Final,
        DebugView::Reflection,
        DebugView::HitMask,
        DebugView::Coverage,
        DebugView::FetchHeat,
        DebugView::HitDistance,
        DebugView::Depth,
        DebugView::Normals,
        DebugView::Pyramid,
        DebugView::Probe,
    ];

    /// Short name for menus and command lines, e.g. `hit-mask`.
    pub fn name(self) -> &'static str {
        match self {
            DebugView::Final => "final",
            DebugView::Reflection => "reflection",
            DebugView::HitMask => "hit-mask",
            DebugView::Coverage => "coverage",
            DebugView::FetchHeat => "fetch-heat",
            DebugView::HitDistance => "hit-distance",
            DebugView::Depth => "depth",
            DebugView::Normals => "normals",
            DebugView::Pyramid => "pyramid",
            DebugView::Probe => "probe",
        }
    }

    /// One line saying how to read the view.
    pub fn description(self) -> &'static str {
        match self {
            DebugView::Final => "the final image",
            DebugView::Reflection => "SSR colour only, premultiplied by coverage; misses black",
            DebugView::HitMask => "water whose reflected ray hit the scene (green) or missed (red)",
            DebugView::Coverage => "coverage (confidence) of the reflected colour, black 0 to white 1",
            DebugView::FetchHeat => "depth fetches per pixel, blue none to red the maximum steps",
            DebugView::HitDistance => "distance to the hit along the ray, blue near to red at the march's reach",
            DebugView::Depth => "distance from the eye, log scale, white at 1 m to black at the far plane",
            DebugView::Normals => "world-space normals of the water and the scene, from their targets (up = green)",
            DebugView::Pyramid => "depth pyramid level (min depth per cell), log scale like the depth view",
            DebugView::Probe => "the planar probe: the boat mirrored about the water plane, whole widened frustum; black when off",
        }
    }

    /// The view called `name` (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.name() == name)
    }

    /// Whether the view reads the water pass's reflection layer and trace data.
    pub fn needs_debug_outputs(self) -> bool {
        !matches!(self, DebugView::Final | DebugView::Depth | DebugView::Normals | DebugView::Pyramid | DebugView::Probe)
    }

    fn code(self) -> u32 {
        Self::ALL.iter().position(|v| *v == self).unwrap_or(0) as u32
    }

    /// `const VIEW_<NAME>: u32` for every view, the codes `debug_view.wgsl` switches on.
    pub fn wgsl_constants() -> String {
        Self::ALL.iter().map(|v| format!("const VIEW_{}: u32 = {}u;\n", v.name().replace('-', "_").to_uppercase(), v.code())).collect()
    }
}

/// `struct DebugParams` in `debug_view.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct DebugViewUniform {
    /// Clip to view.
    pub inv_proj: [[f32; 4]; 4],
    /// Index of the view in [`DebugView::ALL`].
    pub mode: u32,
    /// Fetch count at the top of the heat scale.
    pub max_fetches: f32,
    /// Hit distance at the top of its scale, metres.
    pub max_distance: f32,
    /// Near plane, metres.
    pub near: f32,
    /// Far plane, metres.
    pub far: f32,
    /// Pyramid level shown by [`DebugView::Pyramid`], clamped to the pyramid's levels.
    pub pyramid_level: u32,
    /// Padding to 16 bytes.
    pub _pad: [f32; 2],
    /// The probe's UV rectangle that holds the frame's image ([`DebugViewFrame::probe_region`]).
    pub probe_region: [f32; 4],
}

impl DebugViewUniform {
    /// Parameters of `frame`.
    pub fn new(frame: &DebugViewFrame<'_>) -> Self {
        let (w, h) = (frame.size.0.max(1) as f32, frame.size.1.max(1) as f32);
        let ssr = frame.ssr;
        let refine = if ssr.refine { ssr.refine_steps } else { 0 };
        Self {
            inv_proj: frame.camera.projection(w / h).inverse().to_cols_array_2d(),
            mode: frame.view.code(),
            max_fetches: (ssr.max_steps + refine) as f32,
            max_distance: ssr.max_steps as f32 * ssr.step_size,
            near: frame.camera.near,
            far: frame.camera.far,
            pyramid_level: frame.pyramid_level,
            _pad: [0.0; 2],
            probe_region: frame.probe_region,
        }
    }
}

/// What one debug draw shows and how its data is scaled.
#[derive(Debug, Clone, Copy)]
pub struct DebugViewFrame<'a> {
    /// The view.
    pub view: DebugView,
    /// The camera the renderer drew with.
    pub camera: &'a Camera,
    /// The renderer's size in pixels (for the projection's aspect ratio).
    pub size: (u32, u32),
    /// The SSR settings the renderer traced with. The heat maps are scaled by the linear
    /// march's budget (`max_steps` + refinement, and its reach in metres) whatever the method,
    /// so that methods compare on one scale.
    pub ssr: &'a SsrSettings,
    /// Level shown by [`DebugView::Pyramid`] (0 = full size).
    pub pyramid_level: u32,
    /// [`crate::Renderer::probe_region`]: [`DebugView::Probe`] shows black outside it, where
    /// the probe holds older frames.
    pub probe_region: [f32; 4],
}

/// One renderer's inputs and parameters; make it again when the renderer's targets change.
pub struct DebugViewBindings {
    uniform: wgpu::Buffer,
    group: wgpu::BindGroup,
}

/// The pyramid the pyramid view reads: a storage buffer, absent on a device without storage
/// buffers (WebGL2), where that view reads zeros ([`crate::shaders::read_only_arrays`]).
pub const PYRAMID_ARRAY: crate::shaders::StorageArray =
    crate::shaders::StorageArray { name: "pyramid", element: "f32", group: 0, binding: 10 };

/// The group and binding of the nearest sampler that reads the depths where depth is read as
/// float ([`crate::shaders::depth_reads`]).
pub const DEPTH_SAMPLER: (u32, u32) = (0, 13);

/// Draws a [`DebugView`] of a renderer's output into a caller's render pass.
pub struct DebugViewPass {
    depth: DepthReads,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
    blank: wgpu::TextureView,
}

impl DebugViewPass {
    /// The pipeline for render passes whose colour attachment has `output_format`.
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        let caps = crate::context::Capabilities::of(device);
        let depth = DepthReads::new(device, "DebugViewPass::depth_sampler", DEPTH_SAMPLER.1, wgpu::ShaderStages::FRAGMENT);
        let float = wgpu::TextureSampleType::Float { filterable: true };
        let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
        let d2 = wgpu::TextureViewDimension::D2;
        let mut entries = vec![
            uniform_entry(0, wgpu::ShaderStages::FRAGMENT),
            texture_entry(1, float, d2),
            texture_entry(2, float, d2),
            texture_entry(3, float, d2),
            texture_entry(4, depth.sample_type(), d2),
            sampler_entry(5),
            texture_entry(6, depth.sample_type(), d2),
            texture_entry(7, unfilterable, d2),
            texture_entry(8, unfilterable, d2),
            texture_entry(9, unfilterable, d2),
            uniform_entry(11, wgpu::ShaderStages::FRAGMENT),
            texture_entry(12, float, d2),
        ];
        entries.extend(depth.layout_entry());
        if caps.compute {
            entries.push(super::ssr::pyramid::storage_buffer_entry(PYRAMID_ARRAY.binding, wgpu::ShaderStages::FRAGMENT, true));
        }
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("DebugViewPass::bind_group_layout"),
            entries: &entries,
        });
        let pipeline = pipeline(device, &layout, output_format, &caps);
        // Zero: "no water here" where the debug targets are absent.
        let blank = super::texel_view(device, "DebugViewPass::blank", DEBUG_FORMAT, wgpu::TextureUsages::empty());
        Self { depth, layout, pipeline, sampler: linear_sampler(device, "DebugViewPass::sampler"), blank }
    }

    /// Binds `final_color` (the view the renderer drew into, any filterable float format)
    /// and `renderer`'s targets.
    pub fn bind(&self, device: &wgpu::Device, final_color: &wgpu::TextureView, renderer: &Renderer) -> DebugViewBindings {
        let (targets, water) = (renderer.targets(), renderer.water_targets());
        let uniform = uniform_buffer::<DebugViewUniform>(device, "DebugViewPass::params");
        let (reflection, aux) = match &targets.debug {
            Some(d) => (&d.reflection.view, &d.aux.view),
            None => (&self.blank, &self.blank),
        };
        let view = wgpu::BindingResource::TextureView;
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: view(final_color) },
            wgpu::BindGroupEntry { binding: 2, resource: view(reflection) },
            wgpu::BindGroupEntry { binding: 3, resource: view(aux) },
            wgpu::BindGroupEntry { binding: 4, resource: view(&targets.output_depth.view) },
            wgpu::BindGroupEntry { binding: 5, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            wgpu::BindGroupEntry { binding: 6, resource: view(&targets.scene_depth.view) },
            wgpu::BindGroupEntry { binding: 7, resource: view(&targets.scene_normal.view) },
            wgpu::BindGroupEntry { binding: 8, resource: view(&water.surface_position.view) },
            wgpu::BindGroupEntry { binding: 9, resource: view(&water.surface_normal.view) },
            wgpu::BindGroupEntry { binding: 11, resource: water.ssr.pyramid_layout.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 12, resource: view(&renderer.probe_targets().color.view) },
        ];
        entries.extend(self.depth.group_entry());
        if let Some(pyramid) = &water.ssr.pyramid {
            entries.push(wgpu::BindGroupEntry { binding: PYRAMID_ARRAY.binding, resource: pyramid.buffer.as_entire_binding() });
        }
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("DebugViewPass::bind_group"),
            layout: &self.layout,
            entries: &entries,
        });
        DebugViewBindings { uniform, group }
    }

    /// Uploads what `bindings` will show. Each bindings has its own parameters, so several
    /// renderers can be shown in one frame.
    pub fn prepare(&self, queue: &wgpu::Queue, bindings: &DebugViewBindings, frame: &DebugViewFrame<'_>) {
        queue.write_buffer(&bindings.uniform, 0, bytemuck::bytes_of(&DebugViewUniform::new(frame)));
    }

    /// Draws over the whole current viewport of `pass` (clipped by its scissor rectangle).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, bindings: &DebugViewBindings) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bindings.group, &[]);
        pass.draw(0..3, 0..1);
    }

    /// Fills all of `output` with the view: a render pass of its own.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, bindings: &DebugViewBindings, output: &wgpu::TextureView) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("DebugViewPass::pass"),
            color_attachments: &[super::color_attachment(output, Some(wgpu::Color::BLACK))],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.draw(&mut pass, bindings);
    }
}

fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    format: wgpu::TextureFormat,
    caps: &crate::context::Capabilities,
) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("DebugViewPass::shader"),
        source: wgpu::ShaderSource::Wgsl(crate::shaders::debug_view_module(caps).into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("DebugViewPass::pipeline_layout"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("DebugViewPass::pipeline"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState { module: &module, entry_point: Some("vs_main"), compilation_options: Default::default(), buffers: &[] },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}
