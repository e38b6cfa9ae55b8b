//! `water-ssr scene`: write the built-in scene as a TOML starting point, or check a scene file.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use water_ssr_assets::{default_scene_toml, load_model, load_scene_file, Limits};

use crate::output::{check_writable, write_file};
use crate::UsageError;

/// Options of `water-ssr scene`.
#[derive(clap::Args, Debug, Default)]
pub struct SceneCmdArgs {
    /// Print the built-in scene as a commented scene file (every key, with its range).
    #[arg(long)]
    pub print_default: bool,
    /// Check a scene file, and the model it names, without rendering.
    #[arg(long, value_name = "FILE.toml", conflicts_with = "print_default")]
    pub check: Option<PathBuf>,
    /// Write --print-default to this file instead of standard output (refused if it
    /// exists, unless --force).
    #[arg(long, value_name = "FILE.toml", requires = "print_default")]
    pub out: Option<PathBuf>,
    /// Overwrite --out if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Runs `scene`.
pub fn run(a: SceneCmdArgs) -> anyhow::Result<()> {
    if let Some(path) = &a.check {
        return check(path);
    }
    if !a.print_default {
        return Err(UsageError("give --print-default (write the built-in scene as TOML) or --check FILE.toml".into()).into());
    }
    let text = default_scene_toml();
    match &a.out {
        Some(out) => {
            check_writable(out, a.force)?;
            write_file(out, text.as_bytes(), a.force)?;
            eprintln!("wrote {}", out.display());
        }
        None => std::io::stdout().write_all(text.as_bytes()).context("cannot write to standard output")?,
    }
    Ok(())
}

fn check(path: &std::path::Path) -> anyhow::Result<()> {
    let spec = load_scene_file(path).map_err(|e| UsageError(e.to_string()))?;
    let model = spec.model.unwrap_or_default();
    if let Some(model_path) = &model.path {
        let loaded = load_model(model_path, &model.options(Limits::default())).map_err(|e| UsageError(e.to_string()))?;
        crate::scene_args::report_warnings(model_path, &loaded);
        println!("model {}: {} triangles; placement: {}", model_path.display(), loaded.stats.triangles, loaded.placement);
        println!("water clip: {}", loaded.clip_report);
    }
    let w = &spec.scene.water;
    println!(
        "{}: ok ({} wave(s), sun elevation {} deg, camera at {})",
        path.display(),
        w.waves.len(),
        spec.scene.sun.elevation_deg,
        spec.camera.eye
    );
    Ok(())
}
