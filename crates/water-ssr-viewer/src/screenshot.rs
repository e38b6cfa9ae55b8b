//! Saving the window to PNG files that never replace an existing file.

use std::path::{Path, PathBuf};

use water_ssr::readback::Image;

use crate::files::write_png;

/// File name of screenshot number `n`.
fn numbered(dir: &Path, n: u32) -> PathBuf {
    dir.join(format!("water-ssr-{n:04}.png"))
}

/// Writes `image` to the first free `water-ssr-NNNN.png` in `dir` and returns its path. The
/// file is created exclusively, so a file appearing meanwhile is skipped, never overwritten.
pub fn save_numbered(dir: &Path, image: &Image<u8>) -> anyhow::Result<PathBuf> {
    for n in 1..=9999 {
        let path = numbered(dir, n);
        if path.exists() {
            continue;
        }
        match write_png(&path, image.width, image.height, &image.data, false) {
            Ok(()) => return Ok(path),
            // Another process took this name between the check and the creation.
            Err(_) if path.exists() => continue,
            Err(e) => return Err(e),
        }
    }
    anyhow::bail!("{} already holds screenshots water-ssr-0001.png to water-ssr-9999.png; move some away", dir.display())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screenshots_take_the_next_free_number_and_never_overwrite() {
        let dir = std::env::temp_dir().join(format!("water-ssr-shots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let image = Image { width: 2, height: 1, data: vec![255, 0, 0, 255, 0, 255, 0, 255] };
        std::fs::write(numbered(&dir, 1), b"user file").unwrap();
        let first = save_numbered(&dir, &image).unwrap();
        let second = save_numbered(&dir, &image).unwrap();
        assert_eq!((first.clone(), second), (numbered(&dir, 2), numbered(&dir, 3)));
        assert_eq!(std::fs::read(numbered(&dir, 1)).unwrap(), b"user file");
        let decoded = image::open(&first).unwrap().to_rgba8();
        assert_eq!((decoded.width(), decoded.height(), decoded.into_raw()), (2, 1, image.data));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
