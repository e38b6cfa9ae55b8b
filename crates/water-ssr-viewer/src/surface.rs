//! The window's swap chain: format choice, (re)configuration on resize and vsync changes,
//! and acquiring frames through every outcome wgpu reports.

use std::sync::Arc;

use anyhow::Context;
use water_ssr::GpuContext;
use winit::window::Window;

/// Why no frame was acquired this time; the caller skips drawing and tries again later.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Skip {
    /// The window has zero area (minimised).
    ZeroSize,
    /// The compositor did not hand out an image in time.
    Timeout,
    /// The window is hidden.
    Occluded,
    /// The surface was out of date or lost twice in a row; it has been reconfigured.
    Reconfigured,
    /// wgpu reported a validation error (already logged and counted).
    Validation,
}

/// A window's surface and its configuration.
pub struct WindowSurface {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// Whether `config` has a non-zero size and was applied.
    configured: bool,
}

impl WindowSurface {
    /// Configures `surface` for `window` at its current size.
    pub fn new(ctx: &GpuContext, window: Arc<Window>, surface: wgpu::Surface<'static>, vsync: bool) -> anyhow::Result<Self> {
        let caps = surface.get_capabilities(&ctx.adapter);
        let view_formats = ctx.adapter.get_downlevel_capabilities().flags.contains(wgpu::DownlevelFlags::SURFACE_VIEW_FORMATS);
        let (format, scene_format) = choose_formats(&caps.formats, view_formats)?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width,
            height: size.height,
            present_mode: present_mode(vsync),
            desired_maximum_frame_latency: 2,
            alpha_mode: alpha_mode(&caps.alpha_modes),
            view_formats: if scene_format == format { Vec::new() } else { vec![scene_format] },
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        let mut s = Self { window, surface, config, configured: false };
        s.configure(&ctx.device);
        Ok(s)
    }

    /// The surface's format: egui draws in it (gamma space where the platform allows).
    pub fn format(&self) -> wgpu::TextureFormat {
        self.config.format
    }

    /// The sRGB format of the view the scene is drawn through.
    pub fn scene_format(&self) -> wgpu::TextureFormat {
        self.config.view_formats.first().copied().unwrap_or(self.config.format)
    }

    /// Size in physical pixels; zero while minimised.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Whether vsync is on.
    pub fn vsync(&self) -> bool {
        self.config.present_mode == wgpu::PresentMode::AutoVsync
    }

    /// The present mode asked for.
    pub fn present_mode(&self) -> wgpu::PresentMode {
        self.config.present_mode
    }

    /// Follows a window resize; a zero size leaves the surface unconfigured until the window
    /// has an area again.
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        if size == self.size() && (self.configured || size.0 == 0 || size.1 == 0) {
            return;
        }
        (self.config.width, self.config.height) = size;
        self.configure(device);
    }

    /// Turns vsync on or off.
    pub fn set_vsync(&mut self, device: &wgpu::Device, on: bool) {
        if on != self.vsync() {
            self.config.present_mode = present_mode(on);
            self.configure(device);
        }
    }

    fn configure(&mut self, device: &wgpu::Device) {
        self.configured = self.config.width > 0 && self.config.height > 0;
        if self.configured {
            self.surface.configure(device, &self.config);
        }
    }

    /// The next frame to draw into, or why there is none now. Outdated and lost surfaces are
    /// reconfigured (lost ones recreated) and tried once more.
    pub fn acquire(&mut self, ctx: &GpuContext) -> anyhow::Result<Result<wgpu::SurfaceTexture, Skip>> {
        if !self.configured {
            return Ok(Err(Skip::ZeroSize));
        }
        for attempt in 0..2 {
            match self.surface.get_current_texture() {
                wgpu::CurrentSurfaceTexture::Success(frame) => return Ok(Ok(frame)),
                wgpu::CurrentSurfaceTexture::Suboptimal(frame) => {
                    // Draw this one; the next resize event (or the next acquire) fixes the rest.
                    log::debug!("suboptimal surface frame");
                    return Ok(Ok(frame));
                }
                wgpu::CurrentSurfaceTexture::Timeout => return Ok(Err(Skip::Timeout)),
                wgpu::CurrentSurfaceTexture::Occluded => return Ok(Err(Skip::Occluded)),
                wgpu::CurrentSurfaceTexture::Validation => return Ok(Err(Skip::Validation)),
                wgpu::CurrentSurfaceTexture::Outdated => {
                    log::info!("surface outdated (attempt {attempt}): reconfiguring");
                    self.follow_window(&ctx.device);
                }
                wgpu::CurrentSurfaceTexture::Lost => {
                    log::warn!("surface lost (attempt {attempt}): recreating it");
                    self.surface = ctx.instance.create_surface(self.window.clone()).context("cannot recreate the window surface")?;
                    self.follow_window(&ctx.device);
                }
            }
            if !self.configured {
                return Ok(Err(Skip::ZeroSize));
            }
        }
        Ok(Err(Skip::Reconfigured))
    }

    /// Reconfigures at the window's current size (which may have changed without an event yet).
    fn follow_window(&mut self, device: &wgpu::Device) {
        let size = self.window.inner_size();
        (self.config.width, self.config.height) = (size.width, size.height);
        self.configure(device);
    }
}

/// Opaque where offered: the scene's alpha is not meant for compositing (a page would show
/// through a canvas in a premultiplied mode); else the surface's first mode, as before.
fn alpha_mode(modes: &[wgpu::CompositeAlphaMode]) -> wgpu::CompositeAlphaMode {
    let opaque = wgpu::CompositeAlphaMode::Opaque;
    if modes.contains(&opaque) {
        opaque
    } else {
        modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto)
    }
}

fn present_mode(vsync: bool) -> wgpu::PresentMode {
    if vsync {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}

/// The surface format and the sRGB format to draw the scene in. The renderer writes linear
/// light and relies on the target's sRGB encoding, as in `render`; egui prefers to blend in
/// gamma space, so with view-format support the surface is the non-sRGB twin of the scene's
/// format and the scene is drawn through an sRGB view of it.
fn choose_formats(formats: &[wgpu::TextureFormat], view_formats: bool) -> anyhow::Result<(wgpu::TextureFormat, wgpu::TextureFormat)> {
    use wgpu::TextureFormat as F;
    if view_formats {
        if let Some(f) = formats.iter().copied().find(|f| matches!(f, F::Bgra8Unorm | F::Rgba8Unorm)) {
            return Ok((f, f.add_srgb_suffix()));
        }
    }
    let srgb = formats.iter().copied().find(|f| matches!(f, F::Bgra8UnormSrgb | F::Rgba8UnormSrgb)).ok_or_else(|| {
        anyhow::anyhow!("the window surface offers no 8-bit sRGB format (it offers {formats:?}); use `water-ssr render` instead")
    })?;
    Ok((srgb, srgb))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_srgb_format_is_chosen_or_the_failure_explained() {
        use wgpu::TextureFormat as F;
        assert_eq!(choose_formats(&[F::Bgra8UnormSrgb, F::Bgra8Unorm], true).unwrap(), (F::Bgra8Unorm, F::Bgra8UnormSrgb));
        assert_eq!(choose_formats(&[F::Bgra8Unorm, F::Bgra8UnormSrgb], false).unwrap(), (F::Bgra8UnormSrgb, F::Bgra8UnormSrgb));
        assert_eq!(choose_formats(&[F::Rgba16Float, F::Rgba8UnormSrgb], true).unwrap(), (F::Rgba8UnormSrgb, F::Rgba8UnormSrgb));
        let err = choose_formats(&[F::Rgb10a2Unorm], true).unwrap_err().to_string();
        assert!(err.contains("water-ssr render"), "{err}");
    }
}
