//! # water-ssr-assets
//!
//! The user's own content for the water-ssr renderer: boats loaded from glTF 2.0 (`.gltf`
//! with external or embedded buffers, `.glb`) and Wavefront OBJ (with its MTL when present),
//! placed to float on the water, and scenes described in TOML files. Everything a user can
//! hand in is checked and refused with one line naming the file and the problem; nothing
//! here panics on bad input (the loaders are fuzzed, see `fuzz/`).
//!
//! ```no_run
//! use water_ssr_assets::{load_model, load_scene_file, ModelOptions};
//!
//! let spec = load_scene_file("scenes/calm-dawn.toml".as_ref())?;
//! let mut scene = spec.scene.clone();
//! let model = load_model("boat.glb".as_ref(), &ModelOptions::default())?;
//! eprintln!("{}", model.placement);
//! eprintln!("water clip: {}", model.clip_report);
//! model.apply_to(&mut scene);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Limitations
//! - Materials keep only the base colour: glTF `baseColorFactor` × `COLOR_0` (baked into the
//!   vertex colours) × `baseColorTexture`, OBJ `Kd` × vertex colour × `map_Kd`. The texture
//!   is kept as a texture ([`water_ssr::Mesh::textures`], one part per primitive or object)
//!   and sampled per fragment by the boat pass: trilinear, with mipmaps made on the CPU, and
//!   the glTF sampler's wrap modes (OBJ textures repeat). The sampler's filter modes are
//!   ignored (always trilinear), and so are alpha (the boat is opaque) and texture sets other
//!   than the base colour's. `KHR_texture_transform` on the base-colour texture is applied to
//!   the vertices' coordinates (exact: the transform is affine). Metallic-roughness, normal
//!   maps, emission and transparency are ignored. The boat's Blinn-Phong constants come from
//!   the scene (`[boat]` in a scene file).
//! - The reference tracer samples the texture bilinearly at the base level, where the GPU
//!   picks a mip level: the two agree where the texture is magnified or near its own
//!   resolution on screen; a strongly minified texture shows its mip average on the GPU and
//!   the aliased base level in the reference.
//! - A texture image (glTF or OBJ) that is missing, unreadable or cannot be decoded is warned
//!   about once, naming the image, and the parts using it are drawn untextured (base-colour
//!   factor or `Kd`, times vertex colours); an image over the [`Limits`] is refused, naming
//!   it. A textured part without texture coordinates is drawn untextured, with a warning.
//! - Skins, morph targets and animations are ignored (the bind pose is drawn). Point and
//!   line primitives are skipped with a warning. Of the glTF extensions a file may require,
//!   only `KHR_texture_transform` is supported; the others are refused (Draco, meshopt,
//!   quantization...).
//! - The water clip ([`water_ssr::Scene::water_clip`], [`ClipOption`]) is by default the
//!   hull's cross-section just below its rim, found from the mesh's open edges above the
//!   water, or, for a hull modelled as a closed solid, from the inside of its walls in the
//!   cross-section just above the water. An opening that reaches down to the water, or whose
//!   cross-section there is not closed, gets no cap (reported as a warning). Positions closer
//!   than 10⁻⁵ of the model's size are welded, so a seam with a T-junction or a wider gap is
//!   an open edge: one running down to the water is reported, and where it cuts the rim's
//!   cross-section no cap is made. For those, name a cap mesh ([`ClipOption::File`], in the
//!   model's own units and axes). Openings with nothing around them (a sail of one sheet)
//!   need no cap.
//! - Sizes are bounded by [`Limits`], checked from the file's headers before the data are
//!   allocated.

mod accessor;
mod clip;
mod error;
mod geometry;
mod gltf_load;
mod obj_load;
mod place;
mod read;
pub mod scene_file;
mod texture;

use std::path::Path;

pub use clip::{ClipOption, ClipReport};
pub use error::{ModelError, ModelErrorKind, SceneFileError, SceneFileErrorKind};
pub use place::{Placement, UpAxis, DRAFT_FRACTION, FIT_LENGTH};
pub use scene_file::{default_scene_toml, load_scene_file, parse_scene_str, ModelSpec, SceneSpec};

/// Size limits on what a model may contain. Every limit is checked from the declared sizes
/// (glTF accessor counts and buffer lengths, OBJ face lines, image headers) before the data
/// are read or decoded, so an over-limit file is refused without allocating for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Largest model, buffer, material or image file, in bytes. Default 256 MiB.
    pub max_file_bytes: u64,
    /// Most triangles in the whole model, every instance of a glTF mesh counted. Default 2 million.
    pub max_triangles: u64,
    /// Most vertices read, over all primitives and instances. Default 4 million.
    pub max_vertices: u64,
    /// Most pixels in one texture image. Default 4096 × 4096 = 16 777 216.
    pub max_texture_pixels: u64,
    /// Most pixels over all texture images. Default 4 × 4096 × 4096.
    pub max_total_texture_pixels: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_file_bytes: 256 << 20,
            max_triangles: 2_000_000,
            max_vertices: 4_000_000,
            max_texture_pixels: 4096 * 4096,
            max_total_texture_pixels: 4 * 4096 * 4096,
        }
    }
}

/// How a model is loaded and placed. `None` fields are chosen automatically (see
/// [`Placement`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelOptions {
    /// Uniform scale from model units to metres; default: fit the longest horizontal side to
    /// [`FIT_LENGTH`] metres.
    pub scale: Option<f32>,
    /// Which model axis points up; default [`UpAxis::Y`] (glTF's convention, and what most
    /// OBJ exporters write).
    pub up: Option<UpAxis>,
    /// How deep the bottom of the model sits below the water, metres; default
    /// [`DRAFT_FRACTION`] of the placed length, at most half the placed height.
    pub draft: Option<f32>,
    /// The water clip: automatic (the default), none, or a mesh file.
    pub clip: ClipOption,
    /// Size limits.
    pub limits: Limits,
}

/// What a model file contained.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ModelStats {
    /// Triangles in the final mesh.
    pub triangles: usize,
    /// Vertices in the final mesh.
    pub vertices: usize,
    /// glTF primitive instances or OBJ objects that contributed triangles.
    pub parts: usize,
    /// Base-colour texture images decoded (each drawn as a texture).
    pub textures: usize,
}

/// A model loaded, validated and placed to float: its waterline is y = 0.
#[derive(Debug, Clone)]
pub struct LoadedModel {
    /// The boat mesh in object space, in metres, bottom `placement.draft` below y = 0.
    pub mesh: water_ssr::Mesh,
    /// Where the boat samples the waves: bow, stern, both sides and the centre of its footprint.
    pub float_points: Vec<glam::Vec3>,
    /// The scale, axis and draft chosen.
    pub placement: Placement,
    /// Counts, for reporting.
    pub stats: ModelStats,
    /// The water clip, placed as the mesh is (empty: none).
    pub clip: water_ssr::Mesh,
    /// Which clip the model got and why, for printing.
    pub clip_report: ClipReport,
    /// Things ignored or missing that did not stop the load (a missing MTL file, skipped line
    /// primitives...), one sentence each.
    pub warnings: Vec<String>,
}

impl LoadedModel {
    /// Puts this model in `scene` as the boat, with its own water clip (the embedded boat's
    /// clip belongs to the embedded hull).
    pub fn apply_to(self, scene: &mut water_ssr::Scene) {
        scene.boat = self.mesh;
        scene.water_clip = self.clip;
        scene.float_points = self.float_points;
    }
}

/// The model formats understood, chosen by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelFormat {
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`); the content decides which.
    Gltf,
    /// Wavefront OBJ (`.obj`).
    Obj,
}

impl ModelFormat {
    /// The format for `path`'s extension, if it is one of `.gltf`, `.glb`, `.obj`.
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "gltf" | "glb" => Some(Self::Gltf),
            "obj" => Some(Self::Obj),
            _ => None,
        }
    }
}

/// Loads a boat from a glTF or OBJ file, checks it and places it to float.
pub fn load_model(path: &Path, options: &ModelOptions) -> Result<LoadedModel, ModelError> {
    let err = |kind| ModelError { path: path.to_owned(), kind };
    let format = ModelFormat::from_path(path).ok_or_else(|| {
        err(ModelErrorKind::UnknownFormat(path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default()))
    })?;
    let bytes = read::read_limited(path, options.limits.max_file_bytes).map_err(err)?;
    load_model_bytes(&bytes, format, path, options)
}

/// Loads a model from bytes already in memory. `path` names the model in messages, and its
/// folder is where external buffers, MTL files and images are looked for.
pub fn load_model_bytes(bytes: &[u8], format: ModelFormat, path: &Path, options: &ModelOptions) -> Result<LoadedModel, ModelError> {
    let err = |kind| ModelError { path: path.to_owned(), kind };
    let raw = read_raw(bytes, format, path, &options.limits).map_err(err)?;
    let stats =
        ModelStats { triangles: raw.mesh.triangle_count(), vertices: raw.mesh.vertices.len(), parts: raw.parts, textures: raw.textures };
    let (mesh, placement) = place::place(raw.mesh, options).map_err(err)?;
    let float_points = place::float_points(&mesh);
    let mut warnings = raw.warnings;
    let (clip, clip_report) = match &options.clip {
        ClipOption::Auto => {
            let (cap, report, uncapped) = clip::auto_cap(&mesh);
            warnings.extend(uncapped.into_iter().map(|w| format!("the water clip leaves an opening uncapped: {w}")));
            (cap, report)
        }
        ClipOption::None => (water_ssr::Mesh::default(), ClipReport::Off),
        ClipOption::File(clip_path) => {
            let (cap, clip_warnings) = load_clip(clip_path, path, &placement, &options.limits)?;
            warnings.extend(clip_warnings.into_iter().map(|w| format!("the water clip {}: {w}", clip_path.display())));
            let report = ClipReport::File { path: clip_path.clone(), triangles: cap.triangle_count() };
            (cap, report)
        }
    };
    Ok(LoadedModel { mesh, float_points, placement, stats, clip, clip_report, warnings })
}

/// Reads a model's triangles from `bytes`; `path`'s folder is where the files it refers to
/// are looked for.
fn read_raw(bytes: &[u8], format: ModelFormat, path: &Path, limits: &Limits) -> Result<geometry::RawModel, ModelErrorKind> {
    let base = path.parent().unwrap_or(Path::new(""));
    match format {
        ModelFormat::Gltf => gltf_load::load(bytes, base, limits),
        ModelFormat::Obj => obj_load::load(bytes, base, limits),
    }
}

/// Loads the water-clip mesh file `path` made for `model` (in the model's units and axes)
/// and places it as the model was placed. Its materials are dropped: the clip is depth only.
fn load_clip(path: &Path, model: &Path, placement: &Placement, limits: &Limits) -> Result<(water_ssr::Mesh, Vec<String>), ModelError> {
    let err = |kind| ModelError { path: path.to_owned(), kind: ModelErrorKind::Clip { model: model.to_owned(), source: Box::new(kind) } };
    let format = ModelFormat::from_path(path).ok_or_else(|| {
        err(ModelErrorKind::UnknownFormat(path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default()))
    })?;
    let bytes = read::read_limited(path, limits.max_file_bytes).map_err(err)?;
    let raw = read_raw(&bytes, format, path, limits).map_err(err)?;
    let mut mesh = raw.mesh;
    mesh.textures.clear();
    mesh.parts.clear();
    placement.apply(&mut mesh);
    Ok((mesh, raw.warnings))
}
