//! The min-depth pyramid (Hi-Z) of the scene depth, built by compute each frame for any
//! size (`docs/method.md`, "The depth pyramid").
//!
//! The levels live in one storage buffer, row after row, level after level, described by a
//! [`PyramidLayoutUniform`]. A buffer rather than a mipmapped texture: level reads are plain
//! integer addressing, identical on every backend (lavapipe returned wrong texels for
//! `textureLoad` of the upper mips of a storage-written R32Float texture).

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use crate::passes::{texture_entry_for, uniform_entry, DepthReads};
use crate::readback::{ReadbackError, ScalarImage};

/// Most levels a pyramid can have (a 32768-pixel side); the WGSL array has this length.
pub const MAX_PYRAMID_LEVELS: usize = 16;

/// Mip levels of a pyramid for a `size` target: halving (rounded down) down to 1x1.
pub fn level_count((width, height): (u32, u32)) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// Size of level `level` of a pyramid for a `size` target (wgpu's mip sizes).
pub fn level_size((width, height): (u32, u32), level: u32) -> (u32, u32) {
    ((width >> level).max(1), (height >> level).max(1))
}

/// The level whose texels the occupied bounds are made of (or the top, when there are
/// fewer): cells of 8x8 pixels, tight enough to skip most rays, few enough for one workgroup.
/// Shared with WGSL.
pub const BOUNDS_LEVEL: u32 = 3;

/// `struct PyramidLayout` in `ssr/pyramid_layout.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct PyramidLayoutUniform {
    /// Number of levels.
    pub count: u32,
    /// Offset in the buffer, in texels, of the occupied bounds (four `f32` after the levels).
    pub bounds: u32,
    /// Padding to 16 bytes.
    pub _pad: [u32; 2],
    /// The occupied bounds themselves, copied here from the buffer after each build
    /// ([`DepthPyramidPass::record`]); the CPU writes "none" (min > max). Read as a uniform,
    /// the trace's classification of every pixel pays one broadcast instead of four storage
    /// reads, which llvmpipe makes per pixel (about 10 ms a frame at 1280x720).
    pub occupied: [f32; 4],
    /// Per level: offset of its first texel, width, height, unused.
    pub levels: [[u32; 4]; MAX_PYRAMID_LEVELS],
}

impl PyramidLayoutUniform {
    /// The layout for a `size` target; `None` beyond [`MAX_PYRAMID_LEVELS`] levels.
    pub fn new(size: (u32, u32)) -> Option<Self> {
        let count = level_count(size);
        if count as usize > MAX_PYRAMID_LEVELS {
            return None;
        }
        let mut levels = [[0; 4]; MAX_PYRAMID_LEVELS];
        let mut offset = 0;
        for (level, slot) in levels.iter_mut().enumerate().take(count as usize) {
            let (w, h) = level_size(size, level as u32);
            *slot = [offset, w, h, 0];
            offset += w * h;
        }
        Some(Self { count, bounds: offset, _pad: [0; 2], occupied: [1.0, 1.0, 0.0, 0.0], levels })
    }

    /// Texels in all levels.
    pub fn texels(&self) -> u32 {
        let last = self.levels[self.count as usize - 1];
        last[0] + last[1] * last[2]
    }
}

/// The pyramid of one depth target: its buffer and the bind group of each level's dispatch.
pub struct DepthPyramid {
    /// Every level's NDC depths, `f32`, as [`Self::layout`] places them.
    pub buffer: wgpu::Buffer,
    /// Where each level lies in `buffer`.
    pub layout: PyramidLayoutUniform,
    /// `layout` on the GPU.
    pub layout_buffer: wgpu::Buffer,
    /// Size of level 0.
    pub size: (u32, u32),
    /// Bind group of level `i`'s dispatch (0: the copy of the depth, dispatched only where
    /// there is no level 1 to write it).
    groups: Vec<wgpu::BindGroup>,
}

impl DepthPyramid {
    /// Number of levels.
    pub fn levels(&self) -> u32 {
        self.layout.count
    }

    /// Reads level `level` back to the CPU (waits for the GPU), for tests and tools.
    pub fn read_level(&self, device: &wgpu::Device, queue: &wgpu::Queue, level: u32) -> Result<ScalarImage, ReadbackError> {
        let [offset, width, height, _] = self.layout.levels[level as usize];
        let data = self.read(device, queue, offset, width * height)?;
        Ok(ScalarImage { width, height, data })
    }

    /// Reads the occupied bounds back (waits for the GPU): the UV rectangle `[min x, min y,
    /// max x, max y]` of the texels of level [`BOUNDS_LEVEL`] (or the top) nearer than the far
    /// plane, min > max when there are none. For tests and tools.
    pub fn read_bounds(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<[f32; 4], ReadbackError> {
        let data = self.read(device, queue, self.layout.bounds, 4)?;
        Ok([data[0], data[1], data[2], data[3]])
    }

    fn read(&self, device: &wgpu::Device, queue: &wgpu::Queue, offset: u32, texels: u32) -> Result<Vec<f32>, ReadbackError> {
        let bytes = u64::from(texels) * 4;
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("DepthPyramid::staging"),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("DepthPyramid::read") });
        encoder.copy_buffer_to_buffer(&self.buffer, u64::from(offset) * 4, &staging, 0, bytes);
        queue.submit([encoder.finish()]);
        let data = crate::readback::map_buffer(device, &staging)?;
        Ok(bytemuck::pod_collect_to_vec(&data))
    }
}

/// Builds a [`DepthPyramid`]: a copy of the depth into level 0 and level 1's min reduction
/// from the depth in one dispatch, one min reduction per further level, then the occupied
/// bounds.
pub struct DepthPyramidPass {
    depth: DepthReads,
    layout: wgpu::BindGroupLayout,
    /// Level 0 alone, for a pyramid of one level.
    copy_pipeline: wgpu::ComputePipeline,
    /// Level 0 and level 1 in one dispatch over level 1.
    copy_reduce_pipeline: wgpu::ComputePipeline,
    reduce_pipeline: wgpu::ComputePipeline,
    bounds_pipeline: wgpu::ComputePipeline,
}

const WORKGROUP: u32 = 8;

/// The group and binding of the nearest sampler that reads the depth where depth is read as
/// float (wgpu's GL backend: [`crate::shaders::depth_reads`]).
pub const DEPTH_SAMPLER: (u32, u32) = (0, 4);

impl DepthPyramidPass {
    /// The compute pipelines.
    pub fn new(device: &wgpu::Device) -> Self {
        let caps = crate::context::Capabilities::of(device);
        let compute = wgpu::ShaderStages::COMPUTE;
        let depth = DepthReads::new(device, "DepthPyramidPass::depth_sampler", DEPTH_SAMPLER.1, compute);
        let mut entries = vec![
            texture_entry_for(compute, 0, depth.sample_type(), wgpu::TextureViewDimension::D2),
            storage_buffer_entry(1, wgpu::ShaderStages::COMPUTE, false),
            uniform_entry(2, compute),
            uniform_entry(3, compute),
        ];
        entries.extend(depth.layout_entry());
        let layout = device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("DepthPyramidPass::layout"), entries: &entries });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("DepthPyramidPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::pyramid_module(&caps).into()),
        });
        let pipeline = |label: &str, entry: &str| crate::passes::compute_pipeline(device, label, &[&layout], &module, entry);
        Self {
            copy_pipeline: pipeline("DepthPyramidPass::copy_pipeline", "copy_level0"),
            copy_reduce_pipeline: pipeline("DepthPyramidPass::copy_reduce_pipeline", "copy_reduce"),
            reduce_pipeline: pipeline("DepthPyramidPass::reduce_pipeline", "reduce"),
            bounds_pipeline: pipeline("DepthPyramidPass::bounds_pipeline", "bounds"),
            depth,
            layout,
        }
    }

    /// The pyramid of `depth` (a `Depth32Float` view of `size`); build it again when the
    /// depth target is recreated. `None` when `size` needs more than [`MAX_PYRAMID_LEVELS`].
    pub fn pyramid(&self, device: &wgpu::Device, depth: &wgpu::TextureView, size: (u32, u32)) -> Option<DepthPyramid> {
        let layout = PyramidLayoutUniform::new(size)?;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("DepthPyramid::buffer"),
            size: u64::from(layout.texels() + 4) * 4,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let init = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        let uniform = wgpu::BufferUsages::UNIFORM;
        let layout_buffer = init("DepthPyramid::layout", bytemuck::bytes_of(&layout), uniform | wgpu::BufferUsages::COPY_DST);
        let groups = (0..layout.count)
            .map(|level| {
                let target = init("DepthPyramid::target_level", bytemuck::bytes_of(&[level, 0, 0, 0]), uniform);
                let mut entries = vec![
                    wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(depth) },
                    wgpu::BindGroupEntry { binding: 1, resource: buffer.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 2, resource: layout_buffer.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 3, resource: target.as_entire_binding() },
                ];
                entries.extend(self.depth.group_entry());
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("DepthPyramid::level_group"),
                    layout: &self.layout,
                    entries: &entries,
                })
            })
            .collect();
        Some(DepthPyramid { buffer, layout, layout_buffer, size, groups })
    }

    /// Records the copy (with level 1's reduction where there is a level 1), every further
    /// reduction and the bounds, one dispatch each, in one compute pass (each dispatch sees
    /// the previous one's writes), then the bounds' copy into the layout uniform
    /// ([`PyramidLayoutUniform::occupied`]).
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pyramid: &DepthPyramid,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("DepthPyramidPass::pass"), timestamp_writes: timestamps });
        // Level 0 is written by level 1's dispatch where there is one.
        let fused = pyramid.levels() > 1;
        for (level, group) in pyramid.groups.iter().enumerate().skip(usize::from(fused)) {
            pass.set_pipeline(match level {
                0 => &self.copy_pipeline,
                1 => &self.copy_reduce_pipeline,
                _ => &self.reduce_pipeline,
            });
            pass.set_bind_group(0, group, &[]);
            let (w, h) = level_size(pyramid.size, level as u32);
            pass.dispatch_workgroups(w.div_ceil(WORKGROUP), h.div_ceil(WORKGROUP), 1);
        }
        // One workgroup; any level's group binds the buffer and the layout it reads.
        pass.set_pipeline(&self.bounds_pipeline);
        pass.dispatch_workgroups(1, 1, 1);
        drop(pass);
        let occupied = std::mem::offset_of!(PyramidLayoutUniform, occupied) as u64;
        let bytes = std::mem::size_of::<[f32; 4]>() as u64;
        encoder.copy_buffer_to_buffer(&pyramid.buffer, u64::from(pyramid.layout.bounds) * 4, &pyramid.layout_buffer, occupied, bytes);
    }
}

/// A storage buffer binding for compute.
pub(crate) fn storage_buffer_entry(binding: u32, visibility: wgpu::ShaderStages, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_sizes_halve_down_to_one() {
        assert_eq!(level_count((317, 179)), 9);
        let sizes: Vec<_> = (0..9).map(|l| level_size((317, 179), l)).collect();
        assert_eq!(sizes, [(317, 179), (158, 89), (79, 44), (39, 22), (19, 11), (9, 5), (4, 2), (2, 1), (1, 1)]);
        assert_eq!(level_count((1, 1)), 1);
        assert_eq!(level_count((1920, 1080)), 11);
    }

    #[test]
    fn layout_packs_levels_back_to_back() {
        let l = PyramidLayoutUniform::new((5, 3)).unwrap();
        assert_eq!(l.count, 3);
        assert_eq!(&l.levels[..3], &[[0, 5, 3, 0], [15, 2, 1, 0], [17, 1, 1, 0]]);
        assert_eq!(l.texels(), 18);
        assert!(PyramidLayoutUniform::new((1 << 16, 1)).is_none());
        // Header, the occupied bounds (none until a build copies them in), the levels.
        assert!(l.occupied[0] > l.occupied[2] && l.occupied[1] > l.occupied[3]);
        assert_eq!(std::mem::offset_of!(PyramidLayoutUniform, occupied), 16);
        assert_eq!(std::mem::size_of::<PyramidLayoutUniform>(), 32 + 16 * MAX_PYRAMID_LEVELS);
    }
}
