//! Writing result files without overwriting the user's files unless asked.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::Path;

use anyhow::Context;

use crate::UsageError;

/// Fails early, before any rendering, if `path` exists and `force` is off.
pub fn check_writable(path: &Path, force: bool) -> Result<(), UsageError> {
    if !force && path.exists() {
        return Err(UsageError(format!("{} already exists; pass --force to overwrite it", path.display())));
    }
    Ok(())
}

/// Writes `bytes` to `path`: a new file, or any file with `force`.
pub fn write_file(path: &Path, bytes: &[u8], force: bool) -> anyhow::Result<()> {
    let mut options = OpenOptions::new();
    options.write(true);
    if force {
        options.create(true).truncate(true);
    } else {
        options.create_new(true);
    }
    let mut file = options.open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            anyhow::Error::new(UsageError(format!("{} already exists; pass --force to overwrite it", path.display())))
        } else {
            anyhow::Error::new(e).context(format!("cannot create {}", path.display()))
        }
    })?;
    file.write_all(bytes).with_context(|| format!("cannot write {}", path.display()))
}

/// Encodes RGBA8 pixels as PNG and writes them to `path`.
pub fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8], force: bool) -> anyhow::Result<()> {
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png).write_image_data(width, height, rgba).context("PNG encoding failed")?;
    write_file(path, &png, force)
}

trait WriteImageData {
    fn write_image_data(self, w: u32, h: u32, rgba: &[u8]) -> image::ImageResult<()>;
}

impl<W: Write> WriteImageData for image::codecs::png::PngEncoder<W> {
    fn write_image_data(self, w: u32, h: u32, rgba: &[u8]) -> image::ImageResult<()> {
        use image::ImageEncoder;
        self.write_image(rgba, w, h, image::ExtendedColorType::Rgba8)
    }
}
