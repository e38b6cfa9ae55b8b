//! Rendering without a window: an sRGB output texture that can be read back.

use crate::context::GpuContext;
use crate::error::{ReadbackError, SizeError};
use crate::readback::{read_rgba16f, read_rgba8, Image};
use crate::renderer::{FrameInput, Renderer};
use crate::targets::check_size;
use crate::timing::PassTimings;

/// Format of [`Offscreen`] outputs (and of PNGs written from them).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// An output texture standing in for a window's surface.
pub struct Offscreen {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

impl Offscreen {
    /// An `Rgba8UnormSrgb` target of `size`.
    pub fn new(device: &wgpu::Device, size: (u32, u32)) -> Result<Self, SizeError> {
        check_size(device, size)?;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("Offscreen::texture"),
            size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: OFFSCREEN_FORMAT,
            // Sampled too, so that a debug view can show it.
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        Ok(Self { texture, view })
    }

    /// The output view.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.texture.width(), self.texture.height())
    }

    /// Renders and submits one frame, resizing `renderer` to this target first, and returns
    /// its per-pass GPU times when the adapter has timestamps.
    pub fn render(&self, ctx: &GpuContext, renderer: &mut Renderer, frame: &FrameInput) -> Result<Option<PassTimings>, SizeError> {
        renderer.resize(self.size())?;
        let mut encoder = ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("Offscreen::encoder") });
        renderer.render(&mut encoder, &self.view, frame);
        ctx.queue.submit([encoder.finish()]);
        renderer.end_frame();
        Ok(renderer.read_timings())
    }

    /// The last frame as sRGB RGBA bytes.
    pub fn read(&self, ctx: &GpuContext) -> Result<Image<u8>, ReadbackError> {
        read_rgba8(&ctx.device, &ctx.queue, &self.texture)
    }
}

/// The water pass's debug outputs: `(reflection, aux)`, see [`crate::targets::DebugTargets`].
pub type DebugImages = (Image<f32>, Image<f32>);

/// The debug outputs of the last frame; `None` unless the renderer was made with them.
pub fn read_debug(ctx: &GpuContext, renderer: &Renderer) -> Result<Option<DebugImages>, ReadbackError> {
    let Some(debug) = &renderer.targets().debug else { return Ok(None) };
    let reflection = read_rgba16f(&ctx.device, &ctx.queue, &debug.reflection.texture)?;
    let aux = read_rgba16f(&ctx.device, &ctx.queue, &debug.aux.texture)?;
    Ok(Some((reflection, aux)))
}
