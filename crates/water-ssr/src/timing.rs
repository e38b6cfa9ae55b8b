//! Per-pass GPU time from timestamp queries (through wgpu-profiler), as the seed printed its
//! frame time.

/// GPU milliseconds spent in each pass of one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PassTimings {
    /// `(pass name, milliseconds)` in recording order.
    pub passes: Vec<(&'static str, f64)>,
    /// When each pass of [`Self::passes`] started, milliseconds after the first one did.
    pub starts_ms: Vec<f64>,
    /// From the start of the first pass to the end of the last, milliseconds: the frame on
    /// the GPU, gaps between passes included.
    pub span_ms: f64,
}

impl PassTimings {
    /// Sum over the passes.
    pub fn total_ms(&self) -> f64 {
        self.passes.iter().map(|p| p.1).sum()
    }

    /// The span less the passes' sum: the time between and around the timed passes.
    pub fn between_ms(&self) -> f64 {
        self.span_ms - self.total_ms()
    }
}

/// Per-pass GPU timestamps through [`wgpu_profiler`]: one pass query per timed pass, resolved
/// into the frame's encoder; results come back a frame or more later without stalling
/// ([`Self::poll`]), or at once by waiting for the GPU ([`Self::wait`]). Without
/// `TIMESTAMP_QUERY` the profiler records nothing and both return `None`.
pub struct FrameProfiler {
    profiler: wgpu_profiler::GpuProfiler,
    timestamps: bool,
    /// Whether one overflow of the profiler's pending frames was reported already.
    warned: bool,
    /// The newest frame read back so far.
    latest: Option<PassTimings>,
}

/// Frames the profiler keeps in flight before the oldest must have been read.
const MAX_PENDING_FRAMES: usize = 4;

impl FrameProfiler {
    /// A profiler for `device`, timing when it has `TIMESTAMP_QUERY`.
    pub fn new(device: &wgpu::Device) -> Self {
        let timestamps = device.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let settings = wgpu_profiler::GpuProfilerSettings {
            enable_timer_queries: timestamps,
            enable_debug_groups: false,
            max_num_pending_frames: MAX_PENDING_FRAMES,
        };
        let profiler = wgpu_profiler::GpuProfiler::new(device, settings).expect("these settings are valid");
        Self { profiler, timestamps, warned: false, latest: None }
    }

    /// Whether passes are timed at all.
    pub fn has_timestamps(&self) -> bool {
        self.timestamps
    }

    /// Opens the query of one pass, recorded next into `encoder`; close it with [`Self::end`].
    pub fn begin(&self, name: &'static str, encoder: &mut wgpu::CommandEncoder) -> wgpu_profiler::GpuProfilerQuery {
        self.profiler.begin_pass_query(name, encoder)
    }

    /// Closes a query of [`Self::begin`] once its pass is recorded.
    pub fn end(&self, encoder: &mut wgpu::CommandEncoder, query: wgpu_profiler::GpuProfilerQuery) {
        self.profiler.end_query(encoder, query);
    }

    /// Resolves this frame's queries into `encoder`, after its last timed pass.
    pub fn resolve(&mut self, encoder: &mut wgpu::CommandEncoder) {
        self.profiler.resolve_queries(encoder);
    }

    /// Ends the frame; call after the encoder of [`Self::resolve`] was submitted. When the
    /// caller has not read back [`MAX_PENDING_FRAMES`] frames, the oldest is dropped, and this
    /// is logged once.
    pub fn end_frame(&mut self) {
        if let Err(e) = self.profiler.end_frame() {
            if !self.warned {
                log::info!("GPU pass timings dropped: {e}");
                self.warned = true;
            }
        }
    }

    /// The timings of the newest frame that finished on the GPU since the last call, without
    /// waiting: `None` when none has (or without timestamps).
    pub fn poll(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Option<PassTimings> {
        let _ = device.poll(wgpu::PollType::Poll);
        self.drain(queue)
    }

    /// Waits for every ended frame and returns the last one's timings, whether or not a
    /// [`Self::poll`] already returned them.
    pub fn wait(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Option<PassTimings> {
        device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
        self.drain(queue);
        self.latest.clone()
    }

    /// Reads back every finished frame; returns the newest of them, if any.
    fn drain(&mut self, queue: &wgpu::Queue) -> Option<PassTimings> {
        let mut newest = None;
        while let Some(results) = self.profiler.process_finished_frame(queue.get_timestamp_period()) {
            newest = PassTimings::from_results(&results).or(newest);
        }
        if newest.is_some() {
            self.latest.clone_from(&newest);
        }
        newest
    }
}

impl PassTimings {
    /// The timings of one frame's top-level queries, in recording order; `None` when any
    /// query has no time (timestamps off).
    fn from_results(results: &[wgpu_profiler::GpuTimerQueryResult]) -> Option<Self> {
        let label = |r: &wgpu_profiler::GpuTimerQueryResult| crate::renderer::FramePass::from_name(&r.label);
        let mut times: Vec<(crate::renderer::FramePass, std::ops::Range<f64>)> =
            results.iter().map(|r| Some((label(r)?, r.time.clone()?))).collect::<Option<_>>()?;
        // In recording order, whatever order the queries were closed in.
        times.sort_by_key(|(pass, _)| *pass as usize);
        if times.is_empty() {
            return None;
        }
        let first = times.iter().map(|t| t.1.start).fold(f64::INFINITY, f64::min);
        let last = times.iter().map(|t| t.1.end).fold(f64::NEG_INFINITY, f64::max);
        let ms = |s: f64| s * 1e3;
        Some(Self {
            passes: times.iter().map(|(pass, t)| (pass.name(), ms(t.end - t.start))).collect(),
            starts_ms: times.iter().map(|(_, t)| ms(t.start - first)).collect(),
            span_ms: ms(last - first),
        })
    }
}
