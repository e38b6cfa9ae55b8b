//! Per-pass GPU time from timestamp queries, as the seed printed its frame time.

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
}

/// Timestamp queries written at the start and end of each named render or compute pass.
pub struct GpuTimer {
    names: Vec<&'static str>,
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    period_ns: f64,
}

impl GpuTimer {
    /// A timer for `names` passes; `None` when the device lacks `TIMESTAMP_QUERY`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, names: &[&'static str]) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let count = 2 * names.len() as u32;
        let bytes = u64::from(count) * 8;
        let queries =
            device.create_query_set(&wgpu::QuerySetDescriptor { label: Some("GpuTimer::queries"), ty: wgpu::QueryType::Timestamp, count });
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: bytes, usage, mapped_at_creation: false })
        };
        let resolve = buffer("GpuTimer::resolve", wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC);
        let readback = buffer("GpuTimer::readback", wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
        Some(Self { names: names.to_vec(), queries, resolve, readback, period_ns: f64::from(queue.get_timestamp_period()) })
    }

    /// Timestamp writes for pass number `index` (its position in `names`).
    pub fn pass(&self, index: usize) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(2 * index as u32),
            end_of_pass_write_index: Some(2 * index as u32 + 1),
        }
    }

    /// Timestamp writes for compute pass number `index` (its position in `names`).
    pub fn compute_pass(&self, index: usize) -> wgpu::ComputePassTimestampWrites<'_> {
        wgpu::ComputePassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(2 * index as u32),
            end_of_pass_write_index: Some(2 * index as u32 + 1),
        }
    }

    /// Records the copy of this frame's timestamps to the readback buffer.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.queries, 0..2 * self.names.len() as u32, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, self.resolve.size());
    }

    /// Waits for the last submitted frame and returns its pass times.
    pub fn read(&self, device: &wgpu::Device) -> Option<PassTimings> {
        let slice = self.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
        rx.recv().ok()?.ok()?;
        let ticks: Vec<u64> = bytemuck::pod_collect_to_vec(&slice.get_mapped_range().ok()?);
        self.readback.unmap();
        let passes = self
            .names
            .iter()
            .enumerate()
            .map(|(i, &name)| (name, ticks[2 * i + 1].saturating_sub(ticks[2 * i]) as f64 * self.period_ns * 1e-6))
            .collect();
        let first = ticks.iter().step_by(2).copied().min().unwrap_or(0);
        let last = ticks.iter().skip(1).step_by(2).copied().max().unwrap_or(0);
        let ms = |t: u64| t.saturating_sub(first) as f64 * self.period_ns * 1e-6;
        let starts_ms = ticks.iter().step_by(2).map(|&t| ms(t)).collect();
        Some(PassTimings { passes, starts_ms, span_ms: ms(last) })
    }
}
