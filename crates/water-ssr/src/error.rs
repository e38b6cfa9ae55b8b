//! Typed errors, one enum per operation.

use thiserror::Error;

/// A settings field holds a value outside what the renderer accepts.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid setting `{field}` = {value}: {allowed}")]
pub struct SettingsError {
    /// Dotted path of the offending field, e.g. `ssr.step_size` or `water.waves[2].wavelength`.
    pub field: String,
    /// The rejected value, formatted.
    pub value: String,
    /// What would have been accepted.
    pub allowed: String,
}

impl SettingsError {
    pub(crate) fn new(field: impl Into<String>, value: impl std::fmt::Display, allowed: String) -> Self {
        Self { field: field.into(), value: value.to_string(), allowed }
    }
}

/// Creating a [`crate::GpuContext`] failed.
#[derive(Debug, Error)]
pub enum ContextError {
    /// No adapter matched the request (or `WGPU_ADAPTER_NAME`).
    #[error("no GPU adapter found{0}; on a machine without a GPU install Mesa's lavapipe (Debian: mesa-vulkan-drivers) and set WGPU_BACKEND=vulkan")]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("the GPU adapter refused to create a device: {0}")]
    RequestDevice(#[from] wgpu::RequestDeviceError),
}

/// A render-target size was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum SizeError {
    /// Width or height is zero; wgpu cannot create such a texture.
    #[error("render size {width}x{height} is empty: width and height must both be at least 1")]
    Zero {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// A side exceeds the device's `max_texture_dimension_2d`.
    #[error("render size {width}x{height} exceeds this GPU's limit of {max} pixels per side")]
    TooLarge {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// The device limit.
        max: u32,
    },
}

/// Creating a [`crate::Renderer`] failed.
#[derive(Debug, Error)]
pub enum RendererError {
    /// The requested size was refused.
    #[error(transparent)]
    Size(#[from] SizeError),
    /// The scene's settings are invalid.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// The scene has no triangles to draw.
    #[error("the boat mesh is empty: it needs at least one triangle")]
    EmptyMesh,
}

/// Reading a texture back to the CPU failed.
#[derive(Debug, Error)]
pub enum ReadbackError {
    /// The texture format has no CPU conversion here.
    #[error("reading back texture format {0:?} is not supported")]
    UnsupportedFormat(wgpu::TextureFormat),
    /// Mapping the staging buffer failed.
    #[error("mapping the readback buffer failed: {0}")]
    Map(#[from] wgpu::BufferAsyncError),
    /// Waiting for the GPU failed (device lost or timeout).
    #[error("waiting for the GPU failed: {0}")]
    Poll(#[from] wgpu::PollError),
}
