//! Writing result files (screenshots, the stats report) without overwriting the user's files
//! unless asked. Native only: a web page has no file system to write to.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::Path;

use anyhow::Context;

use crate::UsageError;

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
    use image::ImageEncoder;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
        .context("PNG encoding failed")?;
    write_file(path, &png, force)
}
