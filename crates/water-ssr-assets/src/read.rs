//! Reading files with a size limit checked before anything is allocated.

use std::io::Read;
use std::path::Path;

use crate::error::ModelErrorKind;

/// Reads the model file itself.
pub fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, ModelErrorKind> {
    read_limited_as(path, limit, "the file".into())
}

/// Reads `path`, refusing files over `limit` bytes; `what` names the file in errors.
pub fn read_limited_as(path: &Path, limit: u64, what: String) -> Result<Vec<u8>, ModelErrorKind> {
    let read_err = |source| ModelErrorKind::Read { what: what.clone(), source };
    let file = std::fs::File::open(path).map_err(read_err)?;
    let meta = file.metadata().map_err(read_err)?;
    if !meta.is_file() {
        // Devices and pipes (a URI naming /dev/zero) could be read forever.
        let what_it_is = if meta.is_dir() { "it is a directory" } else { "it is not a regular file" };
        return Err(read_err(std::io::Error::new(std::io::ErrorKind::InvalidInput, what_it_is)));
    }
    let size = meta.len();
    if size > limit {
        return Err(ModelErrorKind::FileTooLarge { what, size, limit });
    }
    let mut bytes = Vec::with_capacity(size as usize);
    // `take` guards against a file that grows while it is read.
    file.take(limit + 1).read_to_end(&mut bytes).map_err(read_err)?;
    if bytes.len() as u64 > limit {
        return Err(ModelErrorKind::FileTooLarge { what, size: bytes.len() as u64, limit });
    }
    Ok(bytes)
}

/// Decodes `%XX` escapes of a relative glTF URI; `None` if they do not form UTF-8.
pub fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("my%20boat.bin").as_deref(), Some("my boat.bin"));
        assert_eq!(percent_decode("plain.bin").as_deref(), Some("plain.bin"));
        assert_eq!(percent_decode("bad%zz.bin"), None);
        assert_eq!(percent_decode("%ff"), None);
        assert_eq!(percent_decode("end%2").as_deref(), Some("end%2"));
    }
}
