//! The scene over the water: the scene pass's colour copied into the output wherever the
//! scene is nearer than the water (`docs/method.md`, "Passes"), within the boat's box on
//! screen. It replaces the seed's third draw of the boat, which shaded every boat fragment
//! again to the same colour.

use glam::{Mat4, Vec2, Vec3};

use super::{color_attachment, fullscreen_pipeline, opaque, texture_entry, Coverage, DepthReads};

/// The group and binding of the nearest sampler that reads depth where depth is read as float
/// ([`crate::shaders::depth_reads`]).
pub const DEPTH_SAMPLER: (u32, u32) = (0, 3);

/// What the overlay reads, all of the output's size.
pub struct OverlayInputs<'a> {
    /// The scene pass's colour (`Rgba16Float`, linear).
    pub scene_color: &'a wgpu::TextureView,
    /// The scene pass's depth.
    pub scene_depth: &'a wgpu::TextureView,
    /// The water's depth (the far plane where no water was drawn).
    pub water_depth: &'a wgpu::TextureView,
}

/// Copies the scene's colour over the water ([`Self::record`]).
pub struct OverlayPass {
    depth: DepthReads,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    /// The output texels this frame copies: x, y, width, height; `None` when the boat's box
    /// is wholly off screen ([`Self::prepare`]).
    scissor: Option<[u32; 4]>,
}

impl OverlayPass {
    /// The pipeline, writing `output_format`.
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        let depth = DepthReads::new(device, "OverlayPass::depth_sampler", DEPTH_SAMPLER.1, wgpu::ShaderStages::FRAGMENT);
        let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
        let mut entries = vec![
            texture_entry(0, unfilterable, wgpu::TextureViewDimension::D2),
            texture_entry(1, depth.sample_type(), wgpu::TextureViewDimension::D2),
            texture_entry(2, depth.sample_type(), wgpu::TextureViewDimension::D2),
        ];
        entries.extend(depth.layout_entry());
        let layout =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("OverlayPass::layout"), entries: &entries });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("OverlayPass::pipeline_layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let caps = crate::context::Capabilities::of(device);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("OverlayPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::overlay_module(&caps).into()),
        });
        let pipeline = fullscreen_pipeline(
            device,
            "OverlayPass::pipeline",
            &pipeline_layout,
            &module,
            "fs_overlay",
            &[opaque(output_format)],
            Coverage::Everywhere,
        );
        Self { depth, layout, pipeline, scissor: None }
    }

    /// The bind group over `inputs` (rebuilt when they are).
    pub fn bind(&self, device: &wgpu::Device, inputs: &OverlayInputs<'_>) -> wgpu::BindGroup {
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(inputs.scene_color) },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(inputs.scene_depth) },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(inputs.water_depth) },
        ];
        entries.extend(self.depth.group_entry());
        device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("OverlayPass::group"), layout: &self.layout, entries: &entries })
    }

    /// Sets this frame's rectangle: the image through `view_proj` (the camera's, times the
    /// boat's model matrix) of the object-space box `bounds` that holds every vertex drawn, on
    /// an output of `size`, with a pixel round it; the whole output when the box reaches
    /// behind the eye or is not known.
    pub fn prepare(&mut self, view_proj: Mat4, bounds: Option<(Vec3, Vec3)>, size: (u32, u32)) {
        let whole = Some([0, 0, size.0, size.1]);
        self.scissor = match bounds.map(|b| super::box_on_screen(view_proj, b, size)) {
            Some(Some((lo, hi))) => texel_rect(lo - 1.0, hi + 1.0, size),
            _ => whole.filter(|r| r[2] > 0 && r[3] > 0),
        };
    }

    /// Copies the scene's colour into `output` over this frame's rectangle, where the
    /// scene's depth is nearer than the water's; the rest of `output` is left as it is.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        group: &wgpu::BindGroup,
        output: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("OverlayPass::pass"),
            color_attachments: &[color_attachment(output, None)],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let Some([x, y, w, h]) = self.scissor else { return };
        pass.set_scissor_rect(x, y, w, h);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// The texels from `lo` to `hi` (texel coordinates, either may lie off the output) within an
/// output of `size`: x, y, width, height; `None` when none are.
fn texel_rect(lo: Vec2, hi: Vec2, size: (u32, u32)) -> Option<[u32; 4]> {
    let max = Vec2::new(size.0 as f32, size.1 as f32);
    let (lo, hi) = (lo.floor().clamp(Vec2::ZERO, max), hi.ceil().clamp(Vec2::ZERO, max));
    let extent = hi - lo;
    (extent.x >= 1.0 && extent.y >= 1.0).then_some([lo.x as u32, lo.y as u32, extent.x as u32, extent.y as u32])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangles_are_clamped_to_the_output_and_empty_off_it() {
        assert_eq!(texel_rect(Vec2::new(-3.2, 4.5), Vec2::new(10.1, 7.0), (8, 6)), Some([0, 4, 8, 2]));
        assert_eq!(texel_rect(Vec2::new(2.5, 1.5), Vec2::new(3.5, 2.5), (8, 6)), Some([2, 1, 2, 2]));
        assert_eq!(texel_rect(Vec2::new(9.0, 1.0), Vec2::new(12.0, 3.0), (8, 6)), None, "right of the output");
        assert_eq!(texel_rect(Vec2::new(1.0, -5.0), Vec2::new(3.0, -1.0), (8, 6)), None, "above it");
    }
}
