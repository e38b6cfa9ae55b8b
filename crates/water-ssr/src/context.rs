//! The GPU context: instance, adapter, device and queue, with validation errors counted.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use crate::error::{ContextError, SettingsError};
use crate::settings::TraceMethod;

/// Which limits [`GpuContext`] asks the adapter's device for.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum LimitsRequest {
    /// wgpu's defaults (WebGPU's), or WebGL2's ([`wgpu::Limits::downlevel_webgl2_defaults`])
    /// where the adapter has no compute shaders or no storage buffers, as on WebGL2; the
    /// texture size limits are the adapter's either way.
    #[default]
    Auto,
    /// WebGL2's limits whatever the adapter offers: no compute, no storage buffers. wgpu then
    /// validates the whole frame against them, so that the browser's WebGL2 path can be tested
    /// on any native adapter. The optional features (timestamps, primitive index) are still
    /// the adapter's.
    WebGl2,
}

impl LimitsRequest {
    /// The request named by the `WATER_SSR_LIMITS` environment variable: `webgl2` for
    /// [`Self::WebGl2`], anything else (or nothing) for [`Self::Auto`].
    pub fn from_env() -> Self {
        match std::env::var("WATER_SSR_LIMITS") {
            Ok(v) if v.eq_ignore_ascii_case("webgl2") => Self::WebGl2,
            _ => Self::Auto,
        }
    }

    /// The limits to request of `adapter`.
    fn limits(self, adapter: &wgpu::Adapter) -> wgpu::Limits {
        let limits = adapter.limits();
        let compute = adapter.get_downlevel_capabilities().flags.contains(wgpu::DownlevelFlags::COMPUTE_SHADERS);
        let webgl2 = self == Self::WebGl2 || !compute || limits.max_storage_buffers_per_shader_stage == 0;
        let base = if webgl2 { wgpu::Limits::downlevel_webgl2_defaults() } else { wgpu::Limits::default() };
        base.using_resolution(limits)
    }
}

/// What the device offers that changes what the renderer can draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capabilities {
    /// Compute shaders and storage buffers (WebGL2 has neither): the Hi-Z method's depth
    /// pyramid is built by compute into a storage buffer, and the exact hit test reads the
    /// mesh from storage buffers. Without them the pyramid's pipelines are not built, the
    /// trace's modules bind no storage buffer (`docs/web.md`, "WebGL2"), Hi-Z is refused and
    /// the exact test is off.
    pub compute: bool,
    /// `Features::PRIMITIVE_INDEX`: triangle ids for the exact hit test.
    pub primitive_index: bool,
    /// `Features::TIMESTAMP_QUERY`: per-pass GPU times.
    pub timestamps: bool,
    /// Depth textures are bound as unfilterable float textures and read through their red
    /// channel through a nearest sampler ([`crate::shaders::depth_reads`]): on wgpu's GL backend, whose GLSL has no
    /// `textureLoad` of a depth texture, and wherever there is no compute, so that the
    /// WebGL2 path runs the same shaders on any backend.
    pub float_depth: bool,
}

impl Capabilities {
    /// The capabilities of `device`, from its features and the limits it was created with.
    pub fn of(device: &wgpu::Device) -> Self {
        let limits = device.limits();
        let features = device.features();
        let compute = limits.max_storage_buffers_per_shader_stage > 0 && limits.max_compute_workgroups_per_dimension > 0;
        Self {
            compute,
            primitive_index: features.contains(wgpu::Features::PRIMITIVE_INDEX),
            timestamps: features.contains(wgpu::Features::TIMESTAMP_QUERY),
            float_depth: !compute || device.adapter_info().backend == wgpu::Backend::Gl,
        }
    }

    /// Everything: the modules of a native Vulkan (or browser WebGPU) device.
    pub const FULL: Self = Self { compute: true, primitive_index: true, timestamps: true, float_depth: false };

    /// WebGL2's: no compute, storage buffers, primitive index or timestamps; depth read as
    /// float.
    pub const WEBGL2: Self = Self { compute: false, primitive_index: false, timestamps: false, float_depth: true };

    /// Whether the exact hit test can run: it needs triangle ids and the mesh in storage
    /// buffers.
    pub fn exact_hits(&self) -> bool {
        self.compute && self.primitive_index
    }

    /// The tracing methods this device runs, in [`TraceMethod::ALL`]'s order.
    pub fn methods(&self) -> Vec<TraceMethod> {
        TraceMethod::ALL.into_iter().filter(|&m| self.check_method(m).is_ok()).collect()
    }

    /// Refuses a method the device cannot run (Hi-Z without compute), saying why.
    pub fn check_method(&self, method: TraceMethod) -> Result<(), SettingsError> {
        if method == TraceMethod::HiZ && !self.compute {
            return Err(SettingsError::new("ssr.method", method.name(), NO_COMPUTE_METHODS.to_owned()));
        }
        Ok(())
    }
}

/// Why Hi-Z is refused without compute, and what runs instead.
pub const NO_COMPUTE_METHODS: &str =
    "linear or dda: this device has no compute shaders or storage buffers (WebGL2), which the Hi-Z depth pyramid needs";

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
    /// The limits follow `WATER_SSR_LIMITS` ([`LimitsRequest::from_env`]).
    pub fn new_headless() -> Result<Self, ContextError> {
        Self::new_headless_with(LimitsRequest::from_env())
    }

    /// [`Self::new_headless`] asking for `limits` (whatever `WATER_SSR_LIMITS` says).
    pub fn new_headless_with(limits: LimitsRequest) -> Result<Self, ContextError> {
        // Without WGPU_BACKEND, try the native APIs first: probing GL/EGL on a headless
        // Linux machine prints display errors, and lavapipe is reached through Vulkan.
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if wgpu::Backends::from_env().is_none() {
            desc.backends = wgpu::Backends::PRIMARY;
            if let Ok(ctx) = pollster::block_on(Self::with_instance_limits_async(wgpu::Instance::new(desc), None, limits)) {
                return Ok(ctx);
            }
            desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        }
        pollster::block_on(Self::with_instance_limits_async(wgpu::Instance::new(desc), None, limits))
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
        Self::with_instance_limits_async(instance, surface, LimitsRequest::Auto).await
    }

    /// [`Self::with_instance_async`] asking for `limits`.
    pub async fn with_instance_limits_async(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
        limits: LimitsRequest,
    ) -> Result<Self, ContextError> {
        let adapter = choose_adapter(&instance, surface).await?;
        let features = adapter.features() & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::PRIMITIVE_INDEX);
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("GpuContext::device"),
                required_features: features,
                required_limits: limits.limits(&adapter),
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

    /// What the device can draw ([`Capabilities::of`]).
    pub fn capabilities(&self) -> Capabilities {
        Capabilities::of(&self.device)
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
