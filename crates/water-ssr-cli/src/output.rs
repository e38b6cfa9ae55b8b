//! Writing result files without overwriting the user's files unless asked.

use std::path::Path;

/// Writing: shared with the viewer, which saves screenshots and its stats report.
pub use water_ssr_viewer::files::{write_file, write_png};

use crate::UsageError;

/// Fails early, before any rendering, if `path` exists and `force` is off.
pub fn check_writable(path: &Path, force: bool) -> Result<(), UsageError> {
    if !force && path.exists() {
        return Err(UsageError(format!("{} already exists; pass --force to overwrite it", path.display())));
    }
    Ok(())
}
