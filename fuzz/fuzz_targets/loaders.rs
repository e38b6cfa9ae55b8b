//! Every input goes to all three parsers of user files: the glTF/GLB loader, the OBJ loader
//! and the scene-file parser. Any panic, hang or abort is a bug; errors are the expected
//! outcome for almost all inputs.

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use water_ssr_assets::{load_model_bytes, parse_scene_str, Limits, ModelFormat, ModelOptions};

fuzz_target!(|data: &[u8]| {
    // Small limits keep each run fast; the checks are the same code at any limit.
    let limits = Limits {
        max_file_bytes: 1 << 20,
        max_triangles: 100_000,
        max_vertices: 200_000,
        max_texture_pixels: 1 << 20,
        max_total_texture_pixels: 1 << 21,
    };
    let options = ModelOptions { limits, ..Default::default() };
    // Relative references (buffers, MTL files, images) resolve in a folder that does not exist.
    let _ = load_model_bytes(data, ModelFormat::Gltf, Path::new("/nonexistent-fuzz-dir/model.gltf"), &options);
    let _ = load_model_bytes(data, ModelFormat::Obj, Path::new("/nonexistent-fuzz-dir/model.obj"), &options);
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_scene_str(text, Path::new("/nonexistent-fuzz-dir"));
    }
});
