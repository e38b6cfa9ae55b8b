//! Where the scene comes from: the embedded default or a `--scene` file, optionally with a
//! `--model` boat, then changed by flags. Every rendering subcommand flattens [`SceneArgs`],
//! [`CameraArgs`] and [`SsrArgs`] and calls [`SceneArgs::resolve`], so they all accept the
//! same options and draw the same model.

use std::path::PathBuf;

use clap::Args;
use water_ssr::{Camera, Scene, SsrSettings, WaterMeshKind};
use water_ssr_assets::{load_model, load_scene_file, ClipOption, Limits, LoadedModel, ModelOptions, SceneSpec, UpAxis};

use crate::args::{CameraArgs, SsrArgs};
use crate::UsageError;

/// Scene options.
#[derive(Args, Debug, Clone, Default)]
pub struct SceneArgs {
    /// Flat water: every wave amplitude zero (a mirror).
    #[arg(long)]
    pub flat: bool,
    /// Scene file (TOML; `water-ssr scene --print-default` writes a starting point). The
    /// camera and SSR flags override its values.
    #[arg(long, value_name = "FILE.toml")]
    pub scene: Option<PathBuf>,
    /// Your own boat instead of the built-in one: glTF 2.0 (.gltf, .glb) or OBJ (with its
    /// MTL). It is placed to float; what was chosen is printed. Overrides the scene file's.
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Model units to metres, e.g. 0.01 for centimetres [default: fit the model's length to 6 m].
    #[arg(long, value_name = "F")]
    pub scale: Option<f32>,
    /// The model's up axis [default: y, glTF's convention].
    #[arg(long, value_name = "y|z")]
    pub up: Option<UpAxis>,
    /// What keeps water out of the model's open hull: auto (a cap across the hull just below
    /// the lowest point of its rim; none for a closed model), none, or a mesh file (.gltf,
    /// .glb, .obj) in the model's own units and axes, placed as the model is. Overrides the
    /// scene file's [model] clip [default: auto].
    #[arg(long, value_name = "auto|none|FILE")]
    pub clip: Option<ClipOption>,
    /// Water mesh: projected (a grid per view, cells of --cell-pixels on screen) or fixed
    /// (the world-space grid of the scene's water.grid_resolution) [default: projected].
    #[arg(long, value_parser = parse_mesh, value_name = "projected|fixed")]
    pub water_mesh: Option<WaterMeshKind>,
    /// Projected water mesh: cell side on screen in pixels, 2..64 [default: 6].
    #[arg(long, value_name = "PX", allow_negative_numbers = true)]
    pub cell_pixels: Option<f32>,
}

/// Parses a water mesh name.
fn parse_mesh(s: &str) -> Result<WaterMeshKind, String> {
    WaterMeshKind::from_name(s).ok_or_else(|| {
        let known: Vec<&str> = WaterMeshKind::ALL.iter().map(|m| m.name()).collect();
        format!("unknown water mesh `{s}`; known: {}", known.join(", "))
    })
}

/// A scene with the camera and SSR settings to render it with.
#[derive(Debug, Clone)]
pub struct ResolvedScene {
    /// The scene.
    pub scene: Scene,
    /// The camera, after command-line overrides.
    pub camera: Camera,
    /// SSR settings, after command-line overrides.
    pub ssr: SsrSettings,
}

impl SceneArgs {
    /// Loads the scene file, then the model, then applies the camera and SSR flags on top of
    /// the scene file's values. Every problem with the user's files is a [`UsageError`].
    pub fn resolve(&self, camera: &CameraArgs, ssr: &SsrArgs) -> anyhow::Result<ResolvedScene> {
        let spec = match &self.scene {
            Some(path) => load_scene_file(path).map_err(|e| UsageError(e.to_string()))?,
            None => SceneSpec::default(),
        };
        let mut scene = spec.scene;
        self.load_model(spec.model.unwrap_or_default(), &mut scene)?;
        if self.flat {
            scene.water = scene.water.flat();
        }
        scene.water.mesh = self.water_mesh.unwrap_or(scene.water.mesh);
        scene.water.cell_pixels = self.cell_pixels.unwrap_or(scene.water.cell_pixels);
        scene.water.validate()?;
        Ok(ResolvedScene { scene, camera: camera.apply(spec.camera)?, ssr: ssr.apply(spec.ssr)? })
    }

    /// Puts the `--model` (or the scene file's model) into `scene`, reporting the placement.
    fn load_model(&self, from_file: water_ssr_assets::ModelSpec, scene: &mut Scene) -> Result<(), UsageError> {
        let Some(path) = self.model.clone().or(from_file.path) else {
            if self.scale.is_some() || self.up.is_some() || self.clip.is_some() {
                return Err(UsageError(
                    "--scale, --up and --clip need a model: give --model FILE or a [model] path in the --scene file".into(),
                ));
            }
            return Ok(());
        };
        let options = ModelOptions {
            scale: self.scale.or(from_file.scale),
            up: self.up.or(from_file.up),
            draft: from_file.draft,
            clip: self.clip.clone().or(from_file.clip).unwrap_or_default(),
            limits: Limits::default(),
        };
        let model = load_model(&path, &options).map_err(|e| match (&self.model, &self.scene) {
            (None, Some(scene)) => UsageError(format!("{e} (the [model] of {})", scene.display())),
            _ => UsageError(e.to_string()),
        })?;
        report_warnings(&path, &model);
        let s = model.stats;
        eprintln!(
            "model {}: {} triangles, {} vertices, {} part(s), {} base-colour texture(s)",
            path.display(),
            s.triangles,
            s.vertices,
            s.parts,
            s.textures
        );
        eprintln!("placement: {}", model.placement);
        report_clip(&model);
        model.apply_to(scene);
        Ok(())
    }
}

/// Prints the model's load warnings on stderr, one line each, naming the model file.
pub fn report_warnings(path: &std::path::Path, model: &LoadedModel) {
    for w in &model.warnings {
        eprintln!("warning: {}: {w}", path.display());
    }
}

/// Prints the water clip chosen on stderr (`warning:` first when openings were left
/// uncapped).
pub fn report_clip(model: &LoadedModel) {
    let warning = if model.clip_report.is_warning() { "warning: " } else { "" };
    eprintln!("{warning}water clip: {}", model.clip_report);
}
