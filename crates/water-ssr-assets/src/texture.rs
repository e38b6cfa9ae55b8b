//! Base-colour textures: decoded with the pixel limits checked from the image header first,
//! into the renderer's [`TextureImage`] (sRGB RGBA8), which the boat pass samples per
//! fragment and the reference tracer at each hit.

use std::io::Cursor;
use std::sync::Arc;

use water_ssr::TextureImage;

use crate::error::ModelErrorKind;
use crate::Limits;

/// What to do with an image that cannot be used: a damaged, missing or unreadable image is
/// a warning (the parts using it are drawn untextured, their colour factors and vertex
/// colours still applied); one over the size limits stays an error, since the limits bound
/// what a file may make the program allocate, not damage. `Ok(None)` after warning.
pub fn warn_unless_limit(
    result: Result<Arc<TextureImage>, ModelErrorKind>,
    warnings: &mut Vec<String>,
    consequence: &str,
) -> Result<Option<Arc<TextureImage>>, ModelErrorKind> {
    match result {
        Ok(image) => Ok(Some(image)),
        Err(e @ (ModelErrorKind::TextureTooLarge { .. } | ModelErrorKind::FileTooLarge { .. })) => Err(e),
        Err(e) => {
            warnings.push(format!("{e}; {consequence}"));
            Ok(None)
        }
    }
}

/// Pixels of textures decoded so far, against [`Limits::max_total_texture_pixels`].
#[derive(Debug, Default)]
pub struct Budget(u64);

/// Decodes a PNG or JPEG image, refusing it from its header if it exceeds the limits.
pub fn decode(bytes: &[u8], what: &str, limits: &Limits, budget: &mut Budget) -> Result<Arc<TextureImage>, ModelErrorKind> {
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
    let empty = || ModelErrorKind::Texture { what: what.to_owned(), message: "is empty (0 pixels)".into() };
    let rgba = image.to_rgba8();
    let (width, height) = (rgba.width(), rgba.height());
    TextureImage::new(width, height, rgba.pixels().map(|p| p.0).collect()).map(Arc::new).ok_or_else(empty)
}
