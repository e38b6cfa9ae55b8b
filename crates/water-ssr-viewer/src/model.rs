//! A user's boat handed to the viewer as bytes (a file dropped on the web page), loaded with
//! the same loader, limits and errors as `--model FILE`.

use std::path::Path;

use water_ssr::Scene;
use water_ssr_assets::{load_model_bytes, ModelError, ModelErrorKind, ModelFormat, ModelOptions};

/// Loads the model file `name` from `bytes` with `--model`'s defaults (fit to 6 m, y up, the
/// automatic water clip) and puts it into `scene`; returns what was loaded and how it was
/// placed, warnings included, one line each.
pub fn load_dropped(name: &str, bytes: &[u8], scene: &mut Scene) -> Result<String, ModelError> {
    let path = Path::new(name);
    let options = ModelOptions::default();
    let err = |kind| ModelError { path: path.to_owned(), kind };
    let format = ModelFormat::from_path(path).ok_or_else(|| {
        err(ModelErrorKind::UnknownFormat(path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default()))
    })?;
    let (size, limit) = (bytes.len() as u64, options.limits.max_file_bytes);
    if size > limit {
        return Err(err(ModelErrorKind::FileTooLarge { what: "the file".into(), size, limit }));
    }
    let model = load_model_bytes(bytes, format, path, &options)?;
    let s = &model.stats;
    let mut lines = vec![
        format!(
            "model {name}: {} triangles, {} vertices, {} part(s), {} base-colour texture(s)",
            s.triangles, s.vertices, s.parts, s.textures
        ),
        format!("placement: {}", model.placement),
        format!("water clip: {}", model.clip_report),
    ];
    lines.extend(model.warnings.iter().map(|w| format!("warning: {name}: {w}")));
    model.apply_to(scene);
    Ok(lines.join("\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropped_files_get_the_loaders_errors_naming_the_file() {
        let mut scene = Scene::default();
        let before = scene.clone();
        let e = load_dropped("notes.txt", b"hello", &mut scene).unwrap_err().to_string();
        assert!(e.contains("notes.txt") && e.contains(".gltf, .glb or .obj"), "{e}");
        let e = load_dropped("boat.glb", b"not a glb", &mut scene).unwrap_err().to_string();
        assert!(e.contains("boat.glb") && e.contains("glTF"), "{e}");
        assert_eq!(scene, before, "a refused file leaves the scene as it was");
    }

    #[test]
    fn a_dropped_obj_replaces_the_boat() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
        let mut scene = Scene::default();
        let summary = load_dropped("tetra.obj", obj, &mut scene).unwrap();
        assert!(summary.starts_with("model tetra.obj: 4 triangles, "), "{summary}");
        assert_ne!(scene, Scene::default(), "the boat was replaced");
    }
}
