//! The bad-input corpus (tests/data/bad, listed in expected.toml): every file is refused with
//! one line that starts with the file's path and says what is wrong; nothing panics. Also the
//! documented limits, lowered so that small files exceed them.

use std::path::{Path, PathBuf};

use water_ssr_assets::{load_model, load_scene_file, Limits, ModelErrorKind, ModelOptions};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data")
}

#[derive(serde::Deserialize)]
struct Manifest {
    support: Vec<String>,
    case: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    file: String,
    names: Option<String>,
    expect: String,
    mentions: Option<String>,
}

fn manifest() -> Manifest {
    let text = std::fs::read_to_string(data().join("bad/expected.toml")).expect("tests/data/bad/expected.toml");
    toml::from_str(&text).expect("expected.toml parses")
}

/// Loads `path` as the CLI would: a scene file and the model it names, or a model.
fn load(path: &Path) -> Result<(), String> {
    if path.extension().is_some_and(|e| e == "toml") {
        let spec = load_scene_file(path).map_err(|e| e.to_string())?;
        let model = spec.model.unwrap_or_default();
        if let Some(model_path) = &model.path {
            load_model(model_path, &model.options(Limits::default())).map_err(|e| e.to_string())?;
        }
        Ok(())
    } else {
        load_model(path, &ModelOptions::default()).map(|_| ()).map_err(|e| e.to_string())
    }
}

#[test]
fn every_bad_file_is_refused_with_one_line_naming_it() {
    let m = manifest();
    let dir = data().join("bad");
    let mut failures = Vec::new();
    for case in &m.case {
        let path = dir.join(&case.file);
        let named = dir.join(case.names.as_deref().unwrap_or(&case.file));
        match std::panic::catch_unwind(|| load(&path)) {
            Err(_) => failures.push(format!("{}: panicked", case.file)),
            Ok(Ok(())) => failures.push(format!("{}: was accepted", case.file)),
            Ok(Err(msg)) => {
                let mentions = case.mentions.as_deref().is_none_or(|m| msg.contains(m));
                let ok = msg.starts_with(&named.display().to_string()) && msg.contains(&case.expect) && mentions && !msg.contains('\n');
                if !ok {
                    failures.push(format!(
                        "{}: got `{msg}`, expected a line starting with {} containing `{}`{}",
                        case.file,
                        named.display(),
                        case.expect,
                        case.mentions.as_deref().map(|m| format!(" and `{m}`")).unwrap_or_default()
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), m.case.len(), failures.join("\n"));
}

#[test]
fn every_file_in_the_corpus_is_a_listed_case() {
    let m = manifest();
    for entry in std::fs::read_dir(data().join("bad")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        let listed = m.case.iter().any(|c| c.file == name) || m.support.contains(&name);
        assert!(listed, "tests/data/bad/{name} is not in expected.toml");
    }
    assert!(m.case.len() >= 40, "the corpus shrank to {} cases", m.case.len());
}

fn limited(limits: Limits) -> ModelOptions {
    ModelOptions { limits, ..Default::default() }
}

#[test]
fn triangle_and_vertex_limits_apply_to_every_format() {
    let models = data().join("models");
    for name in ["skiff.glb", "skiff.gltf", "skiff-embedded.gltf", "dinghy.obj"] {
        let e = load_model(&models.join(name), &limited(Limits { max_triangles: 100, ..Limits::default() })).unwrap_err();
        assert!(matches!(e.kind, ModelErrorKind::TooLarge { what: "triangles", limit: 100, .. }), "{name}: {e}");
        let e = load_model(&models.join(name), &limited(Limits { max_vertices: 100, ..Limits::default() })).unwrap_err();
        assert!(matches!(e.kind, ModelErrorKind::TooLarge { what: "vertices", limit: 100, .. }), "{name}: {e}");
    }
    // Just enough is accepted: the limits are not off by one.
    let full = load_model(&models.join("skiff.glb"), &ModelOptions::default()).unwrap();
    let exact = Limits { max_triangles: full.stats.triangles as u64, ..Limits::default() };
    assert_eq!(load_model(&models.join("skiff.glb"), &limited(exact)).unwrap().stats.triangles, full.stats.triangles);
}

#[test]
fn texture_and_file_size_limits() {
    let models = data().join("models");
    // The stripes texture is 4 x 16 = 64 pixels.
    for name in ["skiff.glb", "skiff.gltf", "skiff-embedded.gltf", "dinghy.obj"] {
        let e = load_model(&models.join(name), &limited(Limits { max_texture_pixels: 63, ..Limits::default() })).unwrap_err();
        assert!(matches!(e.kind, ModelErrorKind::TextureTooLarge { width: 4, height: 16, limit: 63, .. }), "{name}: {e}");
        let e = load_model(&models.join(name), &limited(Limits { max_total_texture_pixels: 63, ..Limits::default() })).unwrap_err();
        assert!(e.to_string().contains("for all textures together"), "{name}: {e}");
    }
    let ok = load_model(&models.join("skiff.glb"), &limited(Limits { max_texture_pixels: 64, ..Limits::default() }));
    assert!(ok.is_ok());
    let e = load_model(&models.join("skiff.glb"), &limited(Limits { max_file_bytes: 1000, ..Limits::default() })).unwrap_err();
    assert!(matches!(e.kind, ModelErrorKind::FileTooLarge { limit: 1000, .. }), "{e}");
    // The external buffer is checked against its declared length before it is read.
    let e = load_model(&models.join("skiff.gltf"), &limited(Limits { max_file_bytes: 10_000, ..Limits::default() })).unwrap_err();
    assert!(e.to_string().contains("buffer 0 is"), "{e}");
}

#[test]
fn bad_placement_options_are_refused() {
    let path = data().join("models/skiff.glb");
    for scale in [0.0, -2.0, f32::NAN, f32::INFINITY, 1e30] {
        let e = load_model(&path, &ModelOptions { scale: Some(scale), ..Default::default() }).unwrap_err();
        assert!(e.to_string().starts_with(&path.display().to_string()) && e.to_string().contains("scale"), "{e}");
    }
    let e = load_model(&path, &ModelOptions { draft: Some(-1.0), ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("draft -1 is not allowed"), "{e}");
}

/// Inputs the fuzzer (fuzz/) found crashing, fed to every parser as the fuzz target does:
/// each must now give an error or a model, never a panic.
#[test]
fn fuzz_regressions_do_not_panic() {
    use water_ssr_assets::{load_model_bytes, parse_scene_str, ModelFormat};
    let mut n = 0;
    for entry in std::fs::read_dir(data().join("fuzz-regressions")).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        let base = Path::new("/nonexistent-fuzz-dir/model");
        for format in [ModelFormat::Gltf, ModelFormat::Obj] {
            let r = std::panic::catch_unwind(|| load_model_bytes(&bytes, format, base, &ModelOptions::default()).map(|_| ()));
            assert!(r.is_ok(), "{} panicked as {format:?}", path.display());
        }
        if let Ok(text) = std::str::from_utf8(&bytes) {
            assert!(std::panic::catch_unwind(|| parse_scene_str(text, base).map(|_| ())).is_ok(), "{} panicked as a scene", path.display());
        }
        n += 1;
    }
    assert!(n >= 1);
}
