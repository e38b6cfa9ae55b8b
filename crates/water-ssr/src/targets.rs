//! Size-dependent render targets, built in one place for both creation and resize.

use crate::error::SizeError;

/// Format of the offscreen scene colour (pass 1): linear HDR, filterable.
pub const SCENE_COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Format of every depth target.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Format of the scene's camera-facing normals (the trace's back-face test).
pub const NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Format of the scene's triangle ids (1 + the index of the boat triangle seen, 0 = none),
/// read by the trace's exact hit test.
pub const TRIANGLE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
/// Format of the water's world position, read by the trace and the shading.
pub const POSITION_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Format of the water's undisplaced grid position (world x, z), from which the surface pass
/// evaluates the normal per pixel.
pub const REST_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg32Float;
/// Format of the debug outputs (reflection layer, trace data).
pub const DEBUG_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// A texture with its default view.
pub struct Target {
    /// The texture.
    pub texture: wgpu::Texture,
    /// Its full view.
    pub view: wgpu::TextureView,
}

impl Target {
    /// A sampled, copyable render target; `label` names it in validation messages.
    pub fn new(device: &wgpu::Device, label: &str, size: (u32, u32), format: wgpu::TextureFormat) -> Self {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC;
        Self::with_usage(device, label, size, format, usage)
    }

    /// A texture of `usage` (storage, say, instead of a render target).
    pub fn with_usage(
        device: &wgpu::Device,
        label: &str,
        size: (u32, u32),
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
    ) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        Self { texture, view }
    }
}

/// The water pass's optional debug outputs.
pub struct DebugTargets {
    /// rgb: SSR colour premultiplied by coverage; a: coverage (0 = miss).
    pub reflection: Target,
    /// r: visible water; g: hit distance (m); b: depth fetches; a: 1 where water was drawn.
    pub aux: Target,
}

/// Every target whose size follows the output.
pub struct SceneTargets {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Pass 1 colour: the boat alone, cleared to transparent black.
    pub scene_color: Target,
    /// Pass 1 depth.
    pub scene_depth: Target,
    /// Pass 1 normals: world space, facing the camera, zero where nothing was drawn.
    pub scene_normal: Target,
    /// Pass 1 triangle ids ([`TRIANGLE_FORMAT`]): 1 + the boat triangle seen, 0 elsewhere.
    pub scene_triangle: Target,
    /// Depth of the hull openings; water behind it is not drawn.
    pub clip_depth: Target,
    /// Depth of the final image (water, then boat).
    pub output_depth: Target,
    /// Reflection layer and trace data, when asked for.
    pub debug: Option<DebugTargets>,
}

impl SceneTargets {
    /// Creates all targets at `size`; refuses a zero or oversized side before wgpu sees it.
    pub fn new(device: &wgpu::Device, size: (u32, u32), debug: bool) -> Result<Self, SizeError> {
        check_size(device, size)?;
        Ok(Self {
            size,
            scene_color: Target::new(device, "SceneTargets::scene_color", size, SCENE_COLOR_FORMAT),
            scene_depth: Target::new(device, "SceneTargets::scene_depth", size, DEPTH_FORMAT),
            scene_normal: Target::new(device, "SceneTargets::scene_normal", size, NORMAL_FORMAT),
            scene_triangle: Target::new(device, "SceneTargets::scene_triangle", size, TRIANGLE_FORMAT),
            clip_depth: Target::new(device, "SceneTargets::clip_depth", size, DEPTH_FORMAT),
            output_depth: Target::new(device, "SceneTargets::output_depth", size, DEPTH_FORMAT),
            debug: debug.then(|| DebugTargets {
                reflection: Target::new(device, "SceneTargets::reflection", size, DEBUG_FORMAT),
                aux: Target::new(device, "SceneTargets::aux", size, DEBUG_FORMAT),
            }),
        })
    }
}

/// Refuses sizes wgpu cannot create: zero, or beyond the device's 2D texture limit.
pub fn check_size(device: &wgpu::Device, (width, height): (u32, u32)) -> Result<(), SizeError> {
    if width == 0 || height == 0 {
        return Err(SizeError::Zero { width, height });
    }
    let max = device.limits().max_texture_dimension_2d;
    if width > max || height > max {
        return Err(SizeError::TooLarge { width, height, max });
    }
    Ok(())
}
