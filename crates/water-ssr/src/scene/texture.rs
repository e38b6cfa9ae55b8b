//! Base-colour textures of the boat: sRGB images, their wrap modes, the mip chain the GPU
//! samples and the bilinear base-level lookup the CPU reference uses.
//!
//! The boat shader samples trilinearly (the GPU picks the mip level); the reference samples
//! the base level bilinearly. Both filter in linear light (an `Rgba8UnormSrgb` texture is
//! decoded before it is filtered), so where the texture is magnified or shown near its own
//! resolution, as in the test views, the two agree; where it is strongly minified the GPU
//! shows the mip average and the reference the aliased base level.

use std::sync::Arc;

use glam::{Vec2, Vec3};

/// How texture coordinates outside [0, 1] wrap (glTF sampler `wrapS` / `wrapT`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wrap {
    /// Tile (glTF's default).
    #[default]
    Repeat,
    /// Clamp to the edge texel.
    Clamp,
    /// Tile, every other copy mirrored.
    Mirror,
}

impl Wrap {
    /// The texel of a row or column of `n` texels that integer coordinate `i` falls on.
    fn texel(self, i: i64, n: u32) -> usize {
        let n = i64::from(n);
        let t = match self {
            Self::Repeat => i.rem_euclid(n),
            Self::Clamp => i.clamp(0, n - 1),
            Self::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m < n {
                    m
                } else {
                    2 * n - 1 - m
                }
            }
        };
        t as usize
    }
}

/// A decoded image: sRGB-encoded RGBA8, row after row from the top (glTF's texture
/// coordinate origin). Alpha is kept but not used: the boat is opaque.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TextureImage {
    width: u32,
    height: u32,
    texels: Vec<[u8; 4]>,
}

impl TextureImage {
    /// An image of `width` x `height` texels; `None` when a side is zero or `texels` does not
    /// hold exactly `width * height` of them.
    pub fn new(width: u32, height: u32, texels: Vec<[u8; 4]>) -> Option<Self> {
        let count = u64::from(width) * u64::from(height);
        (width > 0 && height > 0 && texels.len() as u64 == count).then_some(Self { width, height, texels })
    }

    /// One opaque white texel: what an untextured part is drawn with, so that every part
    /// runs the same shader and a white texel (exactly 1.0) leaves its colour unchanged.
    pub fn white() -> Self {
        Self { width: 1, height: 1, texels: vec![[255; 4]] }
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The texels, row after row from the top.
    pub fn texels(&self) -> &[[u8; 4]] {
        &self.texels
    }

    /// The linear-light colour at `uv` (origin top-left), bilinearly filtered in linear
    /// light at the base level, with `wrap` along u and v; white for non-finite coordinates.
    pub fn sample(&self, uv: Vec2, wrap: [Wrap; 2]) -> Vec3 {
        if !uv.is_finite() {
            return Vec3::ONE;
        }
        let x = f64::from(uv.x) * f64::from(self.width) - 0.5;
        let y = f64::from(uv.y) * f64::from(self.height) - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
        // Clamping keeps absurd coordinates from overflowing the integer conversion.
        let (x0, y0) = (x0.clamp(-1e15, 1e15) as i64, y0.clamp(-1e15, 1e15) as i64);
        let at = |i: i64, j: i64| {
            let (tx, ty) = (wrap[0].texel(i, self.width), wrap[1].texel(j, self.height));
            self.linear(ty * self.width as usize + tx)
        };
        let top = at(x0, y0).lerp(at(x0 + 1, y0), fx);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }

    fn linear(&self, index: usize) -> Vec3 {
        let [r, g, b, _] = self.texels[index];
        Vec3::new(srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b))
    }

    /// The next mip level: half the size (at least 1), each texel the mean of the 2 x 2
    /// texels it covers, averaged in linear light (averaging sRGB values would darken
    /// high-contrast detail). An odd last row or column is folded into its neighbour's mean
    /// by clamping.
    pub fn half(&self) -> Self {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut texels = Vec::with_capacity(w as usize * h as usize);
        for y in 0..h {
            for x in 0..w {
                let mut sum = [0.0f32; 4];
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let sx = (2 * x + dx).min(self.width - 1) as usize;
                    let sy = (2 * y + dy).min(self.height - 1) as usize;
                    let [r, g, b, a] = self.texels[sy * self.width as usize + sx];
                    for (s, v) in sum.iter_mut().zip([srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b)]) {
                        *s += v;
                    }
                    sum[3] += f32::from(a) / 255.0;
                }
                let [r, g, b, a] = sum.map(|s| s * 0.25);
                texels.push([linear_to_srgb(r), linear_to_srgb(g), linear_to_srgb(b), (a * 255.0).round() as u8]);
            }
        }
        Self { width: w, height: h, texels }
    }

    /// Every mip level, from this image down to 1 x 1.
    pub fn mip_chain(&self) -> Vec<Self> {
        let mut levels = vec![self.clone()];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = last.half();
            levels.push(next);
        }
        levels
    }
}

/// A part's base-colour texture: the image (shared between parts and between copies of the
/// scene) and how its coordinates wrap. Its filter is always trilinear.
#[derive(Debug, Clone, PartialEq)]
pub struct BoatTexture {
    /// The image.
    pub image: Arc<TextureImage>,
    /// Wrap along u, then v.
    pub wrap: [Wrap; 2],
}

impl BoatTexture {
    /// The linear-light colour at `uv`, as the reference samples it ([`TextureImage::sample`]).
    pub fn sample(&self, uv: Vec2) -> Vec3 {
        self.image.sample(uv, self.wrap)
    }
}

/// The linear value of an sRGB-encoded byte.
pub fn srgb_to_linear(v: u8) -> f32 {
    let s = f32::from(v) / 255.0;
    if s <= 0.04045 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB byte nearest a linear value in [0, 1].
fn linear_to_srgb(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let s = if v <= 0.003_130_8 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stripes() -> TextureImage {
        TextureImage::new(2, 1, vec![[0, 0, 0, 255], [255, 255, 255, 255]]).unwrap()
    }

    #[test]
    fn bilinear_sampling_and_wrapping() {
        let t = stripes();
        let clamp = [Wrap::Clamp, Wrap::Clamp];
        assert_eq!(t.sample(Vec2::new(0.25, 0.5), clamp), Vec3::ZERO);
        assert_eq!(t.sample(Vec2::new(0.75, 0.5), clamp), Vec3::ONE);
        assert!((t.sample(Vec2::new(0.5, 0.5), clamp) - Vec3::splat(0.5)).abs().max_element() < 1e-6);
        // Repeat: u = 1.25 is u = 0.25; mirror: u = 1.25 is u = 0.75.
        assert_eq!(t.sample(Vec2::new(1.25, 0.5), [Wrap::Repeat; 2]), Vec3::ZERO);
        assert_eq!(t.sample(Vec2::new(1.25, 0.5), [Wrap::Mirror; 2]), Vec3::ONE);
        assert!(t.sample(Vec2::new(1e30, f32::MAX), [Wrap::Repeat, Wrap::Mirror]).is_finite());
        assert_eq!(t.sample(Vec2::new(f32::NAN, 0.0), clamp), Vec3::ONE);
    }

    #[test]
    fn srgb_round_trip() {
        assert_eq!(srgb_to_linear(255), 1.0);
        assert!((srgb_to_linear(188) - 0.5).abs() < 0.01);
        assert!((0..=255u8).all(|v| linear_to_srgb(srgb_to_linear(v)) == v));
    }

    #[test]
    fn mips_average_in_linear_light_down_to_one_texel() {
        let chain = TextureImage::new(4, 2, [[0, 0, 0, 255], [255, 255, 255, 255]].repeat(4)).unwrap().mip_chain();
        let sizes: Vec<(u32, u32)> = chain.iter().map(|l| (l.width(), l.height())).collect();
        assert_eq!(sizes, [(4, 2), (2, 1), (1, 1)]);
        // Black and white average to linear 0.5: sRGB 188, not 128.
        assert_eq!(chain[1].texels(), [[188, 188, 188, 255]; 2]);
        assert_eq!(chain[2].texels(), [[188, 188, 188, 255]]);
        assert!(TextureImage::new(0, 1, vec![]).is_none() && TextureImage::new(2, 2, vec![[0; 4]; 3]).is_none());
        assert_eq!(TextureImage::white().mip_chain().len(), 1);
    }
}
