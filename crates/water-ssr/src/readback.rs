//! Copying textures back to the CPU, for PNG output, tests and the reference comparison.

pub use crate::error::ReadbackError;

/// The pixels of a texture read back to the CPU, tightly packed, row after row.
#[derive(Debug, Clone, PartialEq)]
pub struct Image<T> {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `4 * width * height` channel values (RGBA).
    pub data: Vec<T>,
}

impl<T: Copy> Image<T> {
    /// The RGBA value at pixel (`x`, `y`).
    pub fn pixel(&self, x: u32, y: u32) -> [T; 4] {
        let i = 4 * (y * self.width + x) as usize;
        [self.data[i], self.data[i + 1], self.data[i + 2], self.data[i + 3]]
    }
}

/// Reads an `Rgba8Unorm(Srgb)` / `Bgra8Unorm(Srgb)` texture as RGBA bytes.
pub fn read_rgba8(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Result<Image<u8>, ReadbackError> {
    use wgpu::TextureFormat as F;
    let bgra = match texture.format() {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
        F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
        other => return Err(ReadbackError::UnsupportedFormat(other)),
    };
    let mut img = read_raw(device, queue, texture, 4)?;
    if bgra {
        img.data.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
    }
    Ok(img)
}

/// Reads an `Rgba16Float` texture as RGBA `f32`.
pub fn read_rgba16f(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Result<Image<f32>, ReadbackError> {
    if texture.format() != wgpu::TextureFormat::Rgba16Float {
        return Err(ReadbackError::UnsupportedFormat(texture.format()));
    }
    let raw = read_raw(device, queue, texture, 8)?;
    let data = bytemuck::pod_collect_to_vec::<u8, half::f16>(&raw.data).into_iter().map(f32::from).collect();
    Ok(Image { width: raw.width, height: raw.height, data })
}

/// One channel of a texture read back to the CPU, row after row.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` values.
    pub data: Vec<f32>,
}

impl ScalarImage {
    /// The value at pixel (`x`, `y`).
    pub fn at(&self, x: u32, y: u32) -> f32 {
        self.data[(y * self.width + x) as usize]
    }
}

/// Reads mip `level` of an `R32Float` or `Depth32Float` texture.
pub fn read_r32f(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture, level: u32) -> Result<ScalarImage, ReadbackError> {
    let aspect = match texture.format() {
        wgpu::TextureFormat::R32Float => wgpu::TextureAspect::All,
        wgpu::TextureFormat::Depth32Float => wgpu::TextureAspect::DepthOnly,
        other => return Err(ReadbackError::UnsupportedFormat(other)),
    };
    let raw = read_level(device, queue, texture, 4, level, aspect)?;
    Ok(ScalarImage { width: raw.width, height: raw.height, data: bytemuck::pod_collect_to_vec(&raw.data) })
}

fn read_raw(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture, texel: u32) -> Result<Image<u8>, ReadbackError> {
    read_level(device, queue, texture, texel, 0, wgpu::TextureAspect::All)
}

fn read_level(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    texel: u32,
    level: u32,
    aspect: wgpu::TextureAspect,
) -> Result<Image<u8>, ReadbackError> {
    let (width, height) = ((texture.width() >> level).max(1), (texture.height() >> level).max(1));
    let row = width * texel;
    let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback::buffer"),
        size: u64::from(padded) * u64::from(height),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback::encoder") });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo { texture, mip_level: level, origin: wgpu::Origin3d::ZERO, aspect },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded), rows_per_image: Some(height) },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
    queue.submit([encoder.finish()]);
    let mapped = map_buffer(device, &buffer)?;
    let mut data = Vec::with_capacity((row * height) as usize);
    for r in 0..height as usize {
        data.extend_from_slice(&mapped[r * padded as usize..][..row as usize]);
    }
    Ok(Image { width, height, data })
}

/// Waits for the GPU and returns the contents of a `MAP_READ` buffer.
pub(crate) fn map_buffer(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, ReadbackError> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely())?;
    rx.recv().map_err(|_| ReadbackError::Map(wgpu::BufferAsyncError))??;
    let data = slice.get_mapped_range().map_err(|_| ReadbackError::Map(wgpu::BufferAsyncError))?.to_vec();
    buffer.unmap();
    Ok(data)
}
