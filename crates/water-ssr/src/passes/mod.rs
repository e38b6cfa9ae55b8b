//! The render passes. Each owns its pipelines, layouts, buffers and bind groups, and
//! records into a caller's encoder and texture views.

pub mod boat;
pub mod debug_view;
pub mod overlay;
pub mod planar;
pub mod sky;
pub mod ssr;
pub mod water;

pub use boat::BoatPass;
pub use overlay::{OverlayInputs, OverlayPass};
pub use planar::{PlanarProbePass, ProbeFrame, ProbeTargets};
pub use sky::SkyPass;
pub use ssr::{Misses, SceneTriangles, SsrInputs, SsrPass, SsrTargets, SsrTimestamps, TraceTimestamps, TriangleBuffers, PLACEMENT_BYTES};
pub use water::{ProbeViews, WaterBindings, WaterFrame, WaterInputs, WaterPass, WaterTargets, WaterTimestamps};

/// The eight corners of the box from `lo` to `hi`.
pub(crate) fn box_corners((lo, hi): (glam::Vec3, glam::Vec3)) -> [glam::Vec3; 8] {
    std::array::from_fn(|i| glam::Vec3::new([lo.x, hi.x][i & 1], [lo.y, hi.y][(i >> 1) & 1], [lo.z, hi.z][(i >> 2) & 1]))
}

/// The image of the box `bounds` through `view_proj` on a target of `size`: the smallest and
/// largest texel coordinates (x right, y down; not clamped to the target) of its corners;
/// `None` when a corner lies at or behind the eye, where the image is unbounded.
pub(crate) fn box_on_screen(view_proj: glam::Mat4, bounds: (glam::Vec3, glam::Vec3), size: (u32, u32)) -> Option<(glam::Vec2, glam::Vec2)> {
    let scale = glam::Vec2::new(size.0 as f32, size.1 as f32);
    let (mut lo, mut hi) = (glam::Vec2::splat(f32::INFINITY), glam::Vec2::splat(f32::NEG_INFINITY));
    for corner in box_corners(bounds) {
        let clip = view_proj * corner.extend(1.0);
        if clip.w <= 1e-4 {
            return None;
        }
        let texel = glam::Vec2::new(0.5 + 0.5 * clip.x / clip.w, 0.5 - 0.5 * clip.y / clip.w) * scale;
        lo = lo.min(texel);
        hi = hi.max(texel);
    }
    Some((lo, hi))
}

pub(crate) fn uniform_buffer<T: bytemuck::Pod>(device: &wgpu::Device, label: &str) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: std::mem::size_of::<T>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

pub(crate) fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
        count: None,
    }
}

pub(crate) fn texture_entry(
    binding: u32,
    sample_type: wgpu::TextureSampleType,
    dim: wgpu::TextureViewDimension,
) -> wgpu::BindGroupLayoutEntry {
    texture_entry_for(wgpu::ShaderStages::FRAGMENT, binding, sample_type, dim)
}

pub(crate) fn texture_entry_for(
    visibility: wgpu::ShaderStages,
    binding: u32,
    sample_type: wgpu::TextureSampleType,
    dim: wgpu::TextureViewDimension,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Texture { sample_type, view_dimension: dim, multisampled: false },
        count: None,
    }
}

/// A compute pipeline over bind groups `layouts` (group 0 first).
pub(crate) fn compute_pipeline(
    device: &wgpu::Device,
    label: &str,
    layouts: &[&wgpu::BindGroupLayout],
    module: &wgpu::ShaderModule,
    entry: &str,
) -> wgpu::ComputePipeline {
    let bind_group_layouts: Vec<Option<&wgpu::BindGroupLayout>> = layouts.iter().copied().map(Some).collect();
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &bind_group_layouts,
        immediate_size: 0,
    });
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(label),
        layout: Some(&pipeline_layout),
        module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    })
}

/// The rows of the output from `first` down, the only ones that can show water
/// ([`crate::Camera::first_row_below`] at the waves' highest level): the water's full-screen
/// passes are scissored to them, so that the sky above the horizon costs them nothing, even
/// the classifications that no depth test can reject there.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WaterRows {
    /// The first row, from the top, that can show water.
    pub first: u32,
    /// The output's width and height in pixels, which the rows belong to.
    pub size: (u32, u32),
}

impl WaterRows {
    /// Scissors `pass`, over targets of [`Self::size`], to these rows (at least the last
    /// one); not at all before the first frame's rows are known (`size` zero).
    pub(crate) fn scissor(self, pass: &mut wgpu::RenderPass<'_>) {
        let (width, height) = self.size;
        if width == 0 || height == 0 {
            return;
        }
        let first = self.first.min(height - 1);
        pass.set_scissor_rect(0, first, width, height - first);
    }

    /// The same rows at half resolution (the half-size targets, sizes rounded up), where
    /// texel row k covers rows 2k and 2k + 1.
    pub(crate) fn halved(self) -> Self {
        Self { first: self.first / 2, size: (self.size.0.div_ceil(2), self.size.1.div_ceil(2)) }
    }
}

/// Which pixels a full-screen pass shades, and its depth attachment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Coverage {
    /// Only where the attached depth is nearer than the far plane: the triangle lies on the
    /// far plane (`fullscreen.wgsl`) and passes a "greater" test there, so the other pixels
    /// are rejected before their fragment shader runs. With the water's depth attached (read
    /// only, [`read_only_depth_attachment`]) that is where water was drawn.
    Depth,
    /// Marks a mask for a later [`Coverage::Depth`] pass drawn over it: the triangle lies on
    /// the near plane (`FULLSCREEN_DEPTH` = 0) and is written wherever the fragment shader
    /// does not discard, with no depth from the shader (on llvmpipe a shader's own depth
    /// output costs several times the test it feeds).
    Marks,
    /// Only where a mask that a [`Coverage::Marks`] pipeline drew earlier in the pass is
    /// unmarked (still the far plane): the triangle lies on the far plane and passes a
    /// "less or equal" test there.
    Unmarked,
    /// Narrows a mask marked earlier: runs only where it is marked, as [`Coverage::Depth`],
    /// and unmarks it (writes the far plane) wherever the fragment shader does not discard,
    /// so that a later [`Coverage::Depth`] pass runs only on the pixels it discarded. llvmpipe
    /// still rejects the unmarked blocks before shading, discard and depth write
    /// notwithstanding.
    Unmarks,
    /// Every pixel the scissor rectangle leaves, writing the far plane: a clear of part of a
    /// target.
    Clears,
    /// Every pixel the scissor rectangle leaves, with no depth attachment: the fragment
    /// shader alone decides (by discarding).
    Everywhere,
}

/// A full-screen triangle pipeline (`vs_main` draws it from the vertex index) writing
/// `targets` over `coverage`.
pub(crate) fn fullscreen_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    fragment: &str,
    targets: &[Option<wgpu::ColorTargetState>],
    coverage: Coverage,
) -> wgpu::RenderPipeline {
    fullscreen_pipeline_with(device, label, (layout, module), fragment, targets, coverage, &[])
}

/// [`fullscreen_pipeline`] with the module's override `constants` set.
pub(crate) fn fullscreen_pipeline_with(
    device: &wgpu::Device,
    label: &str,
    (layout, module): (&wgpu::PipelineLayout, &wgpu::ShaderModule),
    fragment: &str,
    targets: &[Option<wgpu::ColorTargetState>],
    coverage: Coverage,
    constants: &[(&str, f64)],
) -> wgpu::RenderPipeline {
    let mut constants = constants.to_vec();
    if coverage == Coverage::Marks {
        constants.push(("FULLSCREEN_DEPTH", 0.0));
    }
    let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState { module, entry_point: Some("vs_main"), compilation_options: options.clone(), buffers: &[] },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: match coverage {
            Coverage::Depth => Some(depth_state(wgpu::CompareFunction::Greater, false)),
            Coverage::Unmarked => Some(depth_state(wgpu::CompareFunction::LessEqual, false)),
            Coverage::Unmarks => Some(depth_state(wgpu::CompareFunction::Greater, true)),
            Coverage::Clears => Some(depth_state(wgpu::CompareFunction::Always, true)),
            Coverage::Marks => Some(depth_state(wgpu::CompareFunction::Always, true)),
            Coverage::Everywhere => None,
        },
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState { module, entry_point: Some(fragment), compilation_options: options, targets }),
        multiview_mask: None,
        cache: None,
    })
}

/// `targets` with nothing written: for a pipeline that shares a pass with others and writes
/// only depth.
pub(crate) fn untouched(targets: &[Option<wgpu::ColorTargetState>]) -> Vec<Option<wgpu::ColorTargetState>> {
    targets.iter().map(|t| t.clone().map(|t| wgpu::ColorTargetState { write_mask: wgpu::ColorWrites::empty(), ..t })).collect()
}

/// An opaque colour target of `format`.
pub(crate) fn opaque(format: wgpu::TextureFormat) -> Option<wgpu::ColorTargetState> {
    Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })
}

pub(crate) fn sampler_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// How a pass reads its depth textures ([`crate::Capabilities::float_depth`]): bound as
/// depth, or as unfilterable float with a nearest sampler at `binding`
/// ([`crate::shaders::depth_reads`]).
pub(crate) struct DepthReads {
    binding: u32,
    visibility: wgpu::ShaderStages,
    /// The nearest sampler, with `float_depth` only.
    sampler: Option<wgpu::Sampler>,
}

impl DepthReads {
    /// For a pass whose modules read depth with [`crate::shaders::depth_reads`]'s sampler at
    /// `binding` (of the group that the depth textures are in), in `visibility`.
    pub(crate) fn new(device: &wgpu::Device, label: &str, binding: u32, visibility: wgpu::ShaderStages) -> Self {
        let float_depth = crate::context::Capabilities::of(device).float_depth;
        let sampler = float_depth.then(|| device.create_sampler(&wgpu::SamplerDescriptor { label: Some(label), ..Default::default() }));
        Self { binding, visibility, sampler }
    }

    /// The sample type of the depth textures' layout entries.
    pub(crate) fn sample_type(&self) -> wgpu::TextureSampleType {
        match self.sampler {
            Some(_) => wgpu::TextureSampleType::Float { filterable: false },
            None => wgpu::TextureSampleType::Depth,
        }
    }

    /// The sampler's layout entry, if any, for the group's layout.
    pub(crate) fn layout_entry(&self) -> Option<wgpu::BindGroupLayoutEntry> {
        self.sampler.as_ref().map(|_| wgpu::BindGroupLayoutEntry {
            binding: self.binding,
            visibility: self.visibility,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
            count: None,
        })
    }

    /// The sampler's bind group entry, if any.
    pub(crate) fn group_entry(&self) -> Option<wgpu::BindGroupEntry<'_>> {
        self.sampler.as_ref().map(|s| wgpu::BindGroupEntry { binding: self.binding, resource: wgpu::BindingResource::Sampler(s) })
    }
}

pub(crate) fn linear_sampler(device: &wgpu::Device, label: &str) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}

pub(crate) fn depth_state(compare: wgpu::CompareFunction, write: bool) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: crate::targets::DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: wgpu::StencilState::default(),
        bias: wgpu::DepthBiasState::default(),
    }
}

pub(crate) fn color_attachment(view: &wgpu::TextureView, clear: Option<wgpu::Color>) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    let load = clear.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear);
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations { load, store: wgpu::StoreOp::Store },
    })
}

pub(crate) fn depth_attachment(view: &wgpu::TextureView, clear: bool) -> Option<wgpu::RenderPassDepthStencilAttachment<'_>> {
    let load = if clear { wgpu::LoadOp::Clear(1.0) } else { wgpu::LoadOp::Load };
    Some(wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations { load, store: wgpu::StoreOp::Store }),
        stencil_ops: None,
    })
}

/// `timestamps` spread over two render passes recorded one after the other: the first
/// writes the beginning, the second the end, so that the query spans both.
pub(crate) fn span_two_passes(
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> (Option<wgpu::RenderPassTimestampWrites<'_>>, Option<wgpu::RenderPassTimestampWrites<'_>>) {
    let Some(t) = timestamps else { return (None, None) };
    let first = wgpu::RenderPassTimestampWrites { end_of_pass_write_index: None, ..t.clone() };
    (Some(first), Some(wgpu::RenderPassTimestampWrites { beginning_of_pass_write_index: None, ..t }))
}

/// A depth target as a read-only attachment, for passes of [`Coverage::Depth`] and
/// [`Coverage::Unmarked`] only.
pub(crate) fn read_only_depth_attachment(view: &wgpu::TextureView) -> Option<wgpu::RenderPassDepthStencilAttachment<'_>> {
    Some(wgpu::RenderPassDepthStencilAttachment { view, depth_ops: None, stencil_ops: None })
}

/// A 1x1 sampled texture of `format` (plus `usage`), zero until something writes it (wgpu
/// zero-initialises textures before their first use): a stand-in for an absent input.
pub(crate) fn texel_view(device: &wgpu::Device, label: &str, format: wgpu::TextureFormat, usage: wgpu::TextureUsages) -> wgpu::TextureView {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width: 1, height: 1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: usage | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}
