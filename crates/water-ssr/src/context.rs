//! The GPU context: instance, adapter, device and queue, with validation errors counted.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use crate::error::ContextError;

/// An adapter, device and queue ready to render, headless or for a window.
pub struct GpuContext {
    /// The wgpu instance (needed to create window surfaces).
    pub instance: wgpu::Instance,
    /// The chosen adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    errors: Arc<AtomicUsize>,
}

impl GpuContext {
    /// A context without a surface. The backend follows `WGPU_BACKEND`, and an adapter whose
    /// name contains `WGPU_ADAPTER_NAME` (case-insensitive) is preferred when that is set.
    pub fn new_headless() -> Result<Self, ContextError> {
        // Without WGPU_BACKEND, try the native APIs first: probing GL/EGL on a headless
        // Linux machine prints display errors, and lavapipe is reached through Vulkan.
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if wgpu::Backends::from_env().is_none() {
            desc.backends = wgpu::Backends::PRIMARY;
            if let Ok(ctx) = Self::with_instance(wgpu::Instance::new(desc), None) {
                return Ok(ctx);
            }
            desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        }
        Self::with_instance(wgpu::Instance::new(desc), None)
    }

    /// A context on `instance` whose adapter can present to `surface` when one is given;
    /// blocks until the GPU answers ([`Self::with_instance_async`] where that cannot be done,
    /// as in a web page).
    pub fn with_instance(instance: wgpu::Instance, surface: Option<&wgpu::Surface<'_>>) -> Result<Self, ContextError> {
        pollster::block_on(Self::with_instance_async(instance, surface))
    }

    /// [`Self::with_instance`] without blocking: a browser hands out its adapter and device
    /// asynchronously.
    pub async fn with_instance_async(instance: wgpu::Instance, surface: Option<&wgpu::Surface<'_>>) -> Result<Self, ContextError> {
        let adapter = choose_adapter(&instance, surface).await?;
        let features = adapter.features() & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::PRIMITIVE_INDEX);
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("GpuContext::device"),
                required_features: features,
                required_limits: wgpu::Limits::default().using_resolution(adapter.limits()),
                ..Default::default()
            })
            .await?;
        let errors = Arc::new(AtomicUsize::new(0));
        let counter = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            counter.fetch_add(1, Ordering::SeqCst);
            log::error!("wgpu validation error: {e}");
        }));
        log::info!("GPU adapter: {:?}", adapter.get_info());
        Ok(Self { instance, adapter, device, queue, errors })
    }

    /// wgpu errors raised so far that no error scope caught (validation, out of memory).
    pub fn error_count(&self) -> usize {
        self.errors.load(Ordering::SeqCst)
    }

    /// Whether per-pass GPU timestamps are available.
    pub fn has_timestamps(&self) -> bool {
        self.device.features().contains(wgpu::Features::TIMESTAMP_QUERY)
    }

    /// A one-line description of the adapter, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)`.
    pub fn adapter_name(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?})", info.name, info.backend)
    }
}

async fn choose_adapter(instance: &wgpu::Instance, surface: Option<&wgpu::Surface<'_>>) -> Result<wgpu::Adapter, ContextError> {
    if let Ok(wanted) = std::env::var("WGPU_ADAPTER_NAME") {
        let wanted = wanted.to_lowercase();
        for adapter in instance.enumerate_adapters(wgpu::Backends::all()).await {
            let fits = surface.is_none_or(|s| adapter.is_surface_supported(s));
            if fits && adapter.get_info().name.to_lowercase().contains(&wanted) {
                return Ok(adapter);
            }
        }
        return Err(ContextError::NoAdapter(format!(" whose name contains `{wanted}` (WGPU_ADAPTER_NAME)")));
    }
    instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or(wgpu::PowerPreference::HighPerformance),
            compatible_surface: surface,
            force_fallback_adapter: false,
            apply_limit_buckets: false,
        })
        .await
        .map_err(|e| ContextError::NoAdapter(format!(" ({e})")))
}
