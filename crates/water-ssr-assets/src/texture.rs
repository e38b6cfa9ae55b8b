//! Base-colour textures: decoded with the pixel limits checked from the image header first,
//! then sampled at vertex texture coordinates to bake them into vertex colours (the boat
//! shader has no texture sampling).

use std::io::Cursor;

use glam::{Vec2, Vec3};

use crate::error::ModelErrorKind;
use crate::Limits;

/// How texture coordinates outside [0, 1] wrap (glTF sampler `wrapS` / `wrapT`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wrap {
    /// Tile.
    Repeat,
    /// Clamp to the edge texel.
    Clamp,
    /// Tile, every other copy mirrored.
    Mirror,
}

impl Wrap {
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

/// A decoded sRGB texture.
#[derive(Debug, Clone)]
pub struct Texture {
    width: u32,
    height: u32,
    /// sRGB-encoded RGB, row after row from the top.
    rgb: Vec<[u8; 3]>,
}

/// Pixels of textures decoded so far, against [`Limits::max_total_texture_pixels`].
#[derive(Debug, Default)]
pub struct Budget(u64);

/// Decodes a PNG or JPEG image, refusing it from its header if it exceeds the limits.
pub fn decode(bytes: &[u8], what: &str, limits: &Limits, budget: &mut Budget) -> Result<Texture, ModelErrorKind> {
    let fail = |e: image::ImageError| ModelErrorKind::Texture { what: what.to_owned(), message: e.to_string() };
    let reader = || image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| fail(e.into()));
    let header = reader()?;
    if header.format().is_none() {
        return Err(ModelErrorKind::Texture { what: what.to_owned(), message: "is not a PNG or JPEG image".into() });
    }
    let (width, height) = header.into_dimensions().map_err(fail)?;
    let pixels = u64::from(width) * u64::from(height);
    let too_large = |limit, scope| ModelErrorKind::TextureTooLarge { what: what.to_owned(), width, height, limit, scope };
    if pixels > limits.max_texture_pixels {
        return Err(too_large(limits.max_texture_pixels, " per image"));
    }
    if budget.0 + pixels > limits.max_total_texture_pixels {
        return Err(too_large(limits.max_total_texture_pixels, " for all textures together"));
    }
    budget.0 += pixels;
    let mut decoder = reader()?;
    let mut decode_limits = image::Limits::default();
    decode_limits.max_image_width = Some(width);
    decode_limits.max_image_height = Some(height);
    // RGBA at 16 bits per channel is the largest decoded form; allow it plus headroom.
    decode_limits.max_alloc = Some(pixels * 8 + (1 << 20));
    decoder.limits(decode_limits);
    let image = decoder.decode().map_err(fail)?;
    if image.width() == 0 || image.height() == 0 {
        return Err(ModelErrorKind::Texture { what: what.to_owned(), message: "is empty (0 pixels)".into() });
    }
    let rgb = image.to_rgb8();
    Ok(Texture { width: rgb.width(), height: rgb.height(), rgb: rgb.pixels().map(|p| p.0).collect() })
}

impl Texture {
    /// The linear-light colour at `uv` (glTF convention: origin top-left), bilinearly
    /// filtered in linear light.
    pub fn sample(&self, uv: Vec2, wrap: (Wrap, Wrap)) -> Vec3 {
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
            let (tx, ty) = (wrap.0.texel(i, self.width), wrap.1.texel(j, self.height));
            srgb_to_linear(self.rgb[ty * self.width as usize + tx])
        };
        let top = at(x0, y0).lerp(at(x0 + 1, y0), fx);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }
}

fn srgb_to_linear(c: [u8; 3]) -> Vec3 {
    let f = |v: u8| {
        let s = f32::from(v) / 255.0;
        if s <= 0.04045 {
            s / 12.92
        } else {
            ((s + 0.055) / 1.055).powf(2.4)
        }
    };
    Vec3::new(f(c[0]), f(c[1]), f(c[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker() -> Texture {
        Texture { width: 2, height: 1, rgb: vec![[0, 0, 0], [255, 255, 255]] }
    }

    #[test]
    fn bilinear_sampling_and_wrapping() {
        let t = checker();
        let clamp = (Wrap::Clamp, Wrap::Clamp);
        assert_eq!(t.sample(Vec2::new(0.25, 0.5), clamp), Vec3::ZERO);
        assert_eq!(t.sample(Vec2::new(0.75, 0.5), clamp), Vec3::ONE);
        assert!((t.sample(Vec2::new(0.5, 0.5), clamp) - Vec3::splat(0.5)).abs().max_element() < 1e-6);
        // Repeat: u = 1.25 is u = 0.25; mirror: u = 1.25 is u = 0.75.
        assert_eq!(t.sample(Vec2::new(1.25, 0.5), (Wrap::Repeat, Wrap::Repeat)), Vec3::ZERO);
        assert_eq!(t.sample(Vec2::new(1.25, 0.5), (Wrap::Mirror, Wrap::Mirror)), Vec3::ONE);
        assert!(t.sample(Vec2::new(1e30, f32::MAX), (Wrap::Repeat, Wrap::Mirror)).is_finite());
    }

    #[test]
    fn srgb_decoding() {
        assert_eq!(srgb_to_linear([255, 0, 0]), Vec3::new(1.0, 0.0, 0.0));
        assert!((srgb_to_linear([188, 188, 188]).x - 0.5).abs() < 0.01);
    }
}
