//! TOML scene files: sun, sky, water (with its list of waves), boat material, camera, SSR
//! settings and model. Every table and every field is optional and defaults to the built-in
//! scene; unknown keys and values of the wrong type are errors naming the line; values out
//! of range are refused by the settings' own `validate()`.
//!
//! A wave in `[[water.waves]]` takes the missing fields from the built-in wave at the same
//! position (the last built-in wave past the end of that list); its `speed`, when not given,
//! follows deep-water dispersion `sqrt(g λ / 2π)` of its wavelength, as the built-in waves do.
//! `[model] path` is relative to the scene file, and so is a `[model] clip` mesh file.
//!
//! [`default_scene_toml`] writes the built-in scene with every field, and loading that text
//! gives back exactly the built-in settings.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use water_ssr::scene::BoatMaterial;
use water_ssr::{
    Camera, Fallback, HitValidation, PlanarSettings, ProbeLookup, Scene, SettingsError, SkySettings, SsrSettings, SunSettings, TraceMethod,
    TraceResolution, WaterMeshKind, WaterSettings, Wave,
};

use crate::clip::ClipOption;
use crate::error::{SceneFileError, SceneFileErrorKind};
use crate::place::UpAxis;

/// Largest scene file read, in bytes.
pub const MAX_SCENE_FILE_BYTES: u64 = 1 << 20;

/// A scene file's content applied to the built-in scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSpec {
    /// The scene, with the embedded boat (a `[model]` is loaded separately: see [`ModelSpec`]).
    pub scene: Scene,
    /// The camera.
    pub camera: Camera,
    /// SSR settings.
    pub ssr: SsrSettings,
    /// The `[model]` table, if present.
    pub model: Option<ModelSpec>,
}

impl Default for SceneSpec {
    /// The built-in scene, camera and SSR settings, with no model.
    fn default() -> Self {
        Self { scene: Scene::default(), camera: Camera::default(), ssr: SsrSettings::default(), model: None }
    }
}

/// The `[model]` table: which file to load and how to place it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelSpec {
    /// The model file, resolved against the scene file's folder.
    pub path: Option<PathBuf>,
    /// Model units to metres.
    pub scale: Option<f32>,
    /// The model's up axis.
    pub up: Option<UpAxis>,
    /// Depth of the model's bottom below the water, metres.
    pub draft: Option<f32>,
    /// The water clip (`auto`, `none`, or a mesh file resolved against the scene file's
    /// folder); `None`: not given (automatic).
    pub clip: Option<ClipOption>,
}

impl ModelSpec {
    /// Placement and clip options from this table, with `limits`.
    pub fn options(&self, limits: crate::Limits) -> crate::ModelOptions {
        let clip = self.clip.clone().unwrap_or_default();
        crate::ModelOptions { scale: self.scale, up: self.up, draft: self.draft, clip, limits }
    }
}

/// What `[model] clip` allows.
const CLIP_ALLOWED: &str = "must be \"auto\", \"none\" or the path of a .gltf, .glb or .obj mesh file, relative to the scene file";

type Rgb = [f64; 3];

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    sun: Option<SunFile>,
    sky: Option<SkyFile>,
    water: Option<WaterFile>,
    boat: Option<BoatFile>,
    camera: Option<CameraFile>,
    ssr: Option<SsrFile>,
    model: Option<ModelFile>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SunFile {
    azimuth_deg: Option<f64>,
    elevation_deg: Option<f64>,
    color: Option<Rgb>,
    intensity: Option<f64>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SkyFile {
    zenith: Option<Rgb>,
    horizon: Option<Rgb>,
    ground: Option<Rgb>,
    sun_size_deg: Option<f64>,
    sun_brightness: Option<f64>,
    ambient: Option<f64>,
    resolution: Option<u32>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WaterFile {
    color: Option<Rgb>,
    diffuse: Option<f64>,
    specular: Option<f64>,
    specular_color: Option<Rgb>,
    shininess: Option<f64>,
    reflectivity: Option<f64>,
    fresnel: Option<bool>,
    fresnel_f0: Option<f64>,
    mesh: Option<MeshFile>,
    cell_pixels: Option<f64>,
    grid_resolution: Option<u32>,
    extent: Option<f64>,
    waves: Option<Vec<WaveFile>>,
}

/// `water.mesh`: how the water is meshed.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum MeshFile {
    Projected,
    Fixed,
}

impl From<MeshFile> for WaterMeshKind {
    fn from(m: MeshFile) -> Self {
        match m {
            MeshFile::Projected => WaterMeshKind::Projected,
            MeshFile::Fixed => WaterMeshKind::Fixed,
        }
    }
}

impl From<WaterMeshKind> for MeshFile {
    fn from(m: WaterMeshKind) -> Self {
        match m {
            WaterMeshKind::Projected => MeshFile::Projected,
            WaterMeshKind::Fixed => MeshFile::Fixed,
        }
    }
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WaveFile {
    amplitude: Option<f64>,
    wavelength: Option<f64>,
    direction_deg: Option<f64>,
    steepness: Option<f64>,
    speed: Option<f64>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoatFile {
    specular: Option<f64>,
    shininess: Option<f64>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    eye: Option<Rgb>,
    target: Option<Rgb>,
    fov_y_deg: Option<f64>,
    near: Option<f64>,
    far: Option<f64>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SsrFile {
    enabled: Option<bool>,
    method: Option<MethodFile>,
    resolution: Option<ResolutionFile>,
    max_steps: Option<u32>,
    step_size: Option<f64>,
    bias: Option<f64>,
    refine: Option<bool>,
    refine_steps: Option<u32>,
    refine_bias: Option<f64>,
    thickness: Option<f64>,
    stride: Option<u32>,
    jitter: Option<f64>,
    max_iterations: Option<u32>,
    hiz_start_steps: Option<u32>,
    validation: Option<bool>,
    exact: Option<bool>,
    fallback: Option<FallbackFile>,
    planar: Option<PlanarFile>,
    reshade: Option<bool>,
}

/// `[ssr.planar]`: the planar fallback's probe.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanarFile {
    scale: Option<f64>,
    margin: Option<f64>,
    steps: Option<u32>,
    lookup: Option<LookupFile>,
}

/// `ssr.planar.lookup`: how the probe is read.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum LookupFile {
    Ray,
    Offset,
}

impl Table<PlanarSettings> for PlanarFile {
    fn apply(self, d: &PlanarSettings) -> PlanarSettings {
        PlanarSettings {
            scale: pick(self.scale, d.scale),
            margin: pick(self.margin, d.margin),
            steps: self.steps.unwrap_or(d.steps),
            lookup: match self.lookup {
                Some(LookupFile::Ray) => ProbeLookup::Ray,
                Some(LookupFile::Offset) => ProbeLookup::Offset,
                None => d.lookup,
            },
        }
    }
    fn stating(p: &PlanarSettings) -> Self {
        let lookup = match p.lookup {
            ProbeLookup::Ray => LookupFile::Ray,
            ProbeLookup::Offset => LookupFile::Offset,
        };
        Self { scale: exact(p.scale), margin: exact(p.margin), steps: Some(p.steps), lookup: Some(lookup) }
    }
}

/// `ssr.fallback`: what fills the reflection where the trace has no answer.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum FallbackFile {
    None,
    Planar,
}

impl From<FallbackFile> for Fallback {
    fn from(f: FallbackFile) -> Self {
        match f {
            FallbackFile::None => Fallback::None,
            FallbackFile::Planar => Fallback::Planar,
        }
    }
}

impl From<Fallback> for FallbackFile {
    fn from(f: Fallback) -> Self {
        match f {
            Fallback::None => FallbackFile::None,
            Fallback::Planar => FallbackFile::Planar,
        }
    }
}

/// `ssr.resolution`: rays per pixel.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum ResolutionFile {
    Full,
    Half,
}

impl From<ResolutionFile> for TraceResolution {
    fn from(r: ResolutionFile) -> Self {
        match r {
            ResolutionFile::Full => TraceResolution::Full,
            ResolutionFile::Half => TraceResolution::Half,
        }
    }
}

impl From<TraceResolution> for ResolutionFile {
    fn from(r: TraceResolution) -> Self {
        match r {
            TraceResolution::Full => ResolutionFile::Full,
            TraceResolution::Half => ResolutionFile::Half,
        }
    }
}

/// `ssr.method`: the tracing method's name.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum MethodFile {
    Linear,
    Dda,
    Hiz,
}

impl From<MethodFile> for TraceMethod {
    fn from(m: MethodFile) -> Self {
        match m {
            MethodFile::Linear => TraceMethod::Linear,
            MethodFile::Dda => TraceMethod::Dda,
            MethodFile::Hiz => TraceMethod::HiZ,
        }
    }
}

impl From<TraceMethod> for MethodFile {
    fn from(m: TraceMethod) -> Self {
        match m {
            TraceMethod::Linear => MethodFile::Linear,
            TraceMethod::Dda => MethodFile::Dda,
            TraceMethod::HiZ => MethodFile::Hiz,
        }
    }
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    path: Option<PathBuf>,
    scale: Option<f64>,
    up: Option<UpAxis>,
    draft: Option<f64>,
    clip: Option<String>,
}

/// Loads and validates a scene file.
pub fn load_scene_file(path: &Path) -> Result<SceneSpec, SceneFileError> {
    let err = |kind| SceneFileError { path: path.to_owned(), kind };
    let size = std::fs::metadata(path).map_err(|e| err(SceneFileErrorKind::Read(e)))?.len();
    if size > MAX_SCENE_FILE_BYTES {
        return Err(err(SceneFileErrorKind::TooLarge { size, limit: MAX_SCENE_FILE_BYTES }));
    }
    let bytes = std::fs::read(path).map_err(|e| err(SceneFileErrorKind::Read(e)))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let (line, column) = line_column(&String::from_utf8_lossy(&e.as_bytes()[..e.utf8_error().valid_up_to()]), usize::MAX);
        err(SceneFileErrorKind::Parse { line, column, message: "the file is not UTF-8 text".into(), key: None })
    })?;
    let base = path.parent().unwrap_or(Path::new(""));
    parse_scene_str(&text, base).map_err(err)
}

/// Parses and validates scene-file text; `base` is the folder `[model] path` is relative to.
pub fn parse_scene_str(text: &str, base: &Path) -> Result<SceneSpec, SceneFileErrorKind> {
    let file: SceneFile = toml::from_str(text).map_err(|e| parse_error(text, e))?;
    let invalid =
        |error: SettingsError| SceneFileErrorKind::Invalid { at: locate(text, &error.field).map(|at| line_column(text, at)), error };
    let spec = file.into_spec(base).map_err(invalid)?;
    spec.scene.validate().map_err(invalid)?;
    spec.camera.validate().map_err(invalid)?;
    spec.ssr.validate().map_err(invalid)?;
    if let Some(m) = &spec.model {
        let bad = |field: &str, v: f32, allowed: &str| {
            invalid(SettingsError { field: field.into(), value: v.to_string(), allowed: allowed.into() })
        };
        if let Some(v) = m.scale.filter(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(bad("model.scale", v, "must be a finite number greater than 0"));
        }
        if let Some(v) = m.draft.filter(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(bad("model.draft", v, "must be a finite number of metres, at least 0"));
        }
    }
    Ok(spec)
}

fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (before.matches('\n').count() + 1, before[line_start..].chars().count() + 1)
}

fn parse_error(text: &str, e: toml::de::Error) -> SceneFileErrorKind {
    let message = e.message().trim().replace('\n', " ");
    let Some(span) = e.span() else { return SceneFileErrorKind::Parse { line: 1, column: 1, message, key: None } };
    let (line, column) = line_column(text, span.start);
    let line_text = text.lines().nth(line - 1).unwrap_or("").trim();
    let key = (!line_text.is_empty()).then(|| line_text.chars().take(60).collect());
    SceneFileErrorKind::Parse { line, column, message, key }
}

/// Byte offset of the dotted settings field (`water.waves[2].wavelength`, `sun.color[1]`)
/// in `text`, or of its nearest given ancestor.
fn locate(text: &str, field: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let mut table = root.get_ref();
    let mut found = None;
    for segment in field.split('.') {
        let (name, index) = match segment.split_once('[') {
            Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (segment, None),
        };
        let Some(value) = table.get(name) else { return found };
        found = Some(value.span().start);
        let mut value = value;
        if let (Some(i), DeValue::Array(items)) = (index, value.get_ref()) {
            let Some(item) = items.get(i) else { return found };
            found = Some(item.span().start);
            value = item;
        }
        match value.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return found,
        }
    }
    found
}

fn pick(v: Option<f64>, d: f32) -> f32 {
    v.map_or(d, |v| v as f32)
}

fn pick3(v: Option<Rgb>, d: [f32; 3]) -> [f32; 3] {
    v.map_or(d, |v| v.map(|c| c as f32))
}

fn vec3(v: Option<Rgb>, d: glam::Vec3) -> glam::Vec3 {
    glam::Vec3::from(pick3(v, d.to_array()))
}

/// A table of the file and the settings it describes.
trait Table<S> {
    /// `defaults` with the keys this table gives.
    fn apply(self, defaults: &S) -> S;
    /// A table that gives every key, with `settings`' values.
    fn stating(settings: &S) -> Self;
}

impl Table<SunSettings> for SunFile {
    fn apply(self, d: &SunSettings) -> SunSettings {
        SunSettings {
            azimuth_deg: pick(self.azimuth_deg, d.azimuth_deg),
            elevation_deg: pick(self.elevation_deg, d.elevation_deg),
            color: pick3(self.color, d.color),
            intensity: pick(self.intensity, d.intensity),
        }
    }
    fn stating(s: &SunSettings) -> Self {
        Self {
            azimuth_deg: exact(s.azimuth_deg),
            elevation_deg: exact(s.elevation_deg),
            color: exact3(s.color),
            intensity: exact(s.intensity),
        }
    }
}

impl Table<SkySettings> for SkyFile {
    fn apply(self, d: &SkySettings) -> SkySettings {
        SkySettings {
            zenith: pick3(self.zenith, d.zenith),
            horizon: pick3(self.horizon, d.horizon),
            ground: pick3(self.ground, d.ground),
            sun_size_deg: pick(self.sun_size_deg, d.sun_size_deg),
            sun_brightness: pick(self.sun_brightness, d.sun_brightness),
            ambient: pick(self.ambient, d.ambient),
            resolution: self.resolution.unwrap_or(d.resolution),
        }
    }
    fn stating(s: &SkySettings) -> Self {
        Self {
            zenith: exact3(s.zenith),
            horizon: exact3(s.horizon),
            ground: exact3(s.ground),
            sun_size_deg: exact(s.sun_size_deg),
            sun_brightness: exact(s.sun_brightness),
            ambient: exact(s.ambient),
            resolution: Some(s.resolution),
        }
    }
}

impl Table<WaterSettings> for WaterFile {
    fn apply(self, d: &WaterSettings) -> WaterSettings {
        let waves = match self.waves {
            None => d.waves.clone(),
            Some(list) => {
                list.into_iter().enumerate().map(|(i, w)| w.apply(d.waves.get(i).or(d.waves.last()).unwrap_or(&FALLBACK_WAVE))).collect()
            }
        };
        WaterSettings {
            waves,
            color: pick3(self.color, d.color),
            diffuse: pick(self.diffuse, d.diffuse),
            specular: pick(self.specular, d.specular),
            specular_color: pick3(self.specular_color, d.specular_color),
            shininess: pick(self.shininess, d.shininess),
            reflectivity: pick(self.reflectivity, d.reflectivity),
            fresnel: self.fresnel.unwrap_or(d.fresnel),
            fresnel_f0: pick(self.fresnel_f0, d.fresnel_f0),
            mesh: self.mesh.map_or(d.mesh, WaterMeshKind::from),
            cell_pixels: pick(self.cell_pixels, d.cell_pixels),
            grid_resolution: self.grid_resolution.unwrap_or(d.grid_resolution),
            extent: pick(self.extent, d.extent),
        }
    }
    fn stating(s: &WaterSettings) -> Self {
        Self {
            color: exact3(s.color),
            diffuse: exact(s.diffuse),
            specular: exact(s.specular),
            specular_color: exact3(s.specular_color),
            shininess: exact(s.shininess),
            reflectivity: exact(s.reflectivity),
            fresnel: Some(s.fresnel),
            fresnel_f0: exact(s.fresnel_f0),
            mesh: Some(s.mesh.into()),
            cell_pixels: exact(s.cell_pixels),
            grid_resolution: Some(s.grid_resolution),
            extent: exact(s.extent),
            waves: Some(s.waves.iter().map(WaveFile::stating).collect()),
        }
    }
}

/// Defaults for a wave when the built-in list is empty.
const FALLBACK_WAVE: Wave = Wave { amplitude: 0.1, wavelength: 9.0, direction_deg: 0.0, steepness: 0.5, speed: 3.748_571_6 };

impl Table<Wave> for WaveFile {
    fn apply(self, d: &Wave) -> Wave {
        let wavelength = pick(self.wavelength, d.wavelength);
        let speed = match (self.speed, self.wavelength) {
            (Some(s), _) => s as f32,
            (None, Some(_)) => Wave::deep_water(0.0, wavelength, 0.0, 0.0).speed,
            (None, None) => d.speed,
        };
        Wave {
            amplitude: pick(self.amplitude, d.amplitude),
            wavelength,
            direction_deg: pick(self.direction_deg, d.direction_deg),
            steepness: pick(self.steepness, d.steepness),
            speed,
        }
    }
    fn stating(w: &Wave) -> Self {
        Self {
            amplitude: exact(w.amplitude),
            wavelength: exact(w.wavelength),
            direction_deg: exact(w.direction_deg),
            steepness: exact(w.steepness),
            speed: exact(w.speed),
        }
    }
}

impl Table<BoatMaterial> for BoatFile {
    fn apply(self, d: &BoatMaterial) -> BoatMaterial {
        BoatMaterial { specular: pick(self.specular, d.specular), shininess: pick(self.shininess, d.shininess) }
    }
    fn stating(m: &BoatMaterial) -> Self {
        Self { specular: exact(m.specular), shininess: exact(m.shininess) }
    }
}

impl Table<Camera> for CameraFile {
    fn apply(self, d: &Camera) -> Camera {
        Camera {
            eye: vec3(self.eye, d.eye),
            target: vec3(self.target, d.target),
            fov_y_deg: pick(self.fov_y_deg, d.fov_y_deg),
            near: pick(self.near, d.near),
            far: pick(self.far, d.far),
        }
    }
    fn stating(c: &Camera) -> Self {
        Self {
            eye: exact3(c.eye.to_array()),
            target: exact3(c.target.to_array()),
            fov_y_deg: exact(c.fov_y_deg),
            near: exact(c.near),
            far: exact(c.far),
        }
    }
}

impl Table<SsrSettings> for SsrFile {
    fn apply(self, d: &SsrSettings) -> SsrSettings {
        SsrSettings {
            enabled: self.enabled.unwrap_or(d.enabled),
            max_steps: self.max_steps.unwrap_or(d.max_steps),
            step_size: pick(self.step_size, d.step_size),
            bias: pick(self.bias, d.bias),
            refine: self.refine.unwrap_or(d.refine),
            refine_steps: self.refine_steps.unwrap_or(d.refine_steps),
            refine_bias: pick(self.refine_bias, d.refine_bias),
            method: self.method.map_or(d.method, TraceMethod::from),
            resolution: self.resolution.map_or(d.resolution, TraceResolution::from),
            thickness: pick(self.thickness, d.thickness),
            stride: self.stride.unwrap_or(d.stride),
            jitter: pick(self.jitter, d.jitter),
            max_iterations: self.max_iterations.unwrap_or(d.max_iterations),
            hiz_start_steps: self.hiz_start_steps.unwrap_or(d.hiz_start_steps),
            validation: {
                let v = match self.validation {
                    Some(true) => HitValidation::default(),
                    Some(false) => HitValidation::off(),
                    None => d.validation,
                };
                HitValidation { exact: self.exact.unwrap_or(v.exact), ..v }
            },
            fallback: self.fallback.map_or(d.fallback, Fallback::from),
            planar: merged(self.planar, &d.planar),
            reshade: self.reshade.unwrap_or(d.reshade),
        }
    }
    fn stating(r: &SsrSettings) -> Self {
        Self {
            enabled: Some(r.enabled),
            max_steps: Some(r.max_steps),
            step_size: exact(r.step_size),
            bias: exact(r.bias),
            refine: Some(r.refine),
            refine_steps: Some(r.refine_steps),
            refine_bias: exact(r.refine_bias),
            method: Some(r.method.into()),
            resolution: Some(r.resolution.into()),
            thickness: exact(r.thickness),
            stride: Some(r.stride),
            jitter: exact(r.jitter),
            max_iterations: Some(r.max_iterations),
            hiz_start_steps: Some(r.hiz_start_steps),
            validation: Some(r.validation != HitValidation::off()),
            exact: Some(r.validation.exact),
            fallback: Some(r.fallback.into()),
            planar: Some(PlanarFile::stating(&r.planar)),
            reshade: Some(r.reshade),
        }
    }
}

/// `table` applied to `defaults`, or `defaults` when the file has no such table.
fn merged<S: Clone, T: Table<S>>(table: Option<T>, defaults: &S) -> S {
    table.map_or_else(|| defaults.clone(), |t| t.apply(defaults))
}

impl SceneFile {
    fn into_spec(self, base: &Path) -> Result<SceneSpec, SettingsError> {
        let mut scene = Scene::default();
        scene.sun = merged(self.sun, &scene.sun);
        scene.sky = merged(self.sky, &scene.sky);
        scene.water = merged(self.water, &scene.water);
        scene.material = merged(self.boat, &scene.material);
        let model = match self.model {
            None => None,
            Some(m) => {
                let clip = m.clip.map(|c| match c.parse::<ClipOption>() {
                    Ok(ClipOption::File(p)) => Ok(ClipOption::File(base.join(p))),
                    Ok(other) => Ok(other),
                    Err(_) => Err(SettingsError { field: "model.clip".into(), value: format!("{c:?}"), allowed: CLIP_ALLOWED.into() }),
                });
                Some(ModelSpec {
                    path: m.path.map(|p| base.join(p)),
                    scale: m.scale.map(|v| v as f32),
                    up: m.up,
                    draft: m.draft.map(|v| v as f32),
                    clip: clip.transpose()?,
                })
            }
        };
        let (camera, ssr) = (merged(self.camera, &Camera::default()), merged(self.ssr, &SsrSettings::default()));
        Ok(SceneSpec { scene, camera, ssr, model })
    }
}

/// An f32 as the f64 with the same shortest decimal form, so `0.1f32` is written `0.1`
/// and reads back as the same f32.
fn exact(v: f32) -> Option<f64> {
    Some(v.to_string().parse().unwrap_or(f64::from(v)))
}

fn exact3(v: [f32; 3]) -> Option<Rgb> {
    Some(v.map(|c| c.to_string().parse().unwrap_or(f64::from(c))))
}

/// Every field of the built-in scene, as the file would state it.
fn default_file() -> SceneFile {
    let s = Scene::default();
    SceneFile {
        sun: Some(SunFile::stating(&s.sun)),
        sky: Some(SkyFile::stating(&s.sky)),
        water: Some(WaterFile::stating(&s.water)),
        boat: Some(BoatFile::stating(&s.material)),
        camera: Some(CameraFile::stating(&Camera::default())),
        ssr: Some(SsrFile::stating(&SsrSettings::default())),
        model: None,
    }
}

/// What each key means and allows, appended as a comment when the default is printed.
const COMMENTS: &[(&str, &str)] = &[
    ("sun.azimuth_deg", "degrees, counter-clockwise from +X toward -Z; any finite value"),
    ("sun.elevation_deg", "degrees above the horizon, -90..90"),
    ("sun.color", "linear RGB, each 0..1"),
    ("sun.intensity", "multiplier on color, 0..100"),
    ("sky.zenith", "linear RGB straight up, each 0..1"),
    ("sky.horizon", "linear RGB at the horizon, each 0..1"),
    ("sky.ground", "linear RGB below the horizon, each 0..1"),
    ("sky.sun_size_deg", "angular radius of the sun disc, 0.05..20"),
    ("sky.sun_brightness", "sun disc brightness relative to sun.color, 0..1000"),
    ("sky.ambient", "ambient light as a fraction of the horizon colour, 0..4"),
    ("sky.resolution", "cube-map face size in texels, 4..4096"),
    ("water.color", "body colour, linear RGB, each 0..1"),
    ("water.diffuse", "Lambert coefficient, 0..1"),
    ("water.specular", "sun glint coefficient, 0..10"),
    ("water.specular_color", "linear RGB, each 0..1"),
    ("water.shininess", "Blinn-Phong exponent, 1..10000"),
    ("water.reflectivity", "weight of the reflection (SSR hit or sky), 0..1"),
    ("water.fresnel", "weight the reflection by Schlick's Fresnel term instead of reflectivity"),
    ("water.fresnel_f0", "Fresnel reflectance at normal incidence, 0..1 (water: 0.02)"),
    ("water.mesh", "\"projected\" (a grid per view, the default) or \"fixed\" (the world-space grid)"),
    ("water.cell_pixels", "projected mesh: cell side on screen, pixels, 2..64"),
    ("water.grid_resolution", "fixed mesh: grid cells per side, 8..2048"),
    ("water.extent", "how far the water reaches (fixed: half the grid's side), metres, 1..100000"),
    ("water.waves.amplitude", "crest height, metres, 0..10"),
    ("water.waves.wavelength", "crest to crest, metres, (0, 10000]"),
    ("water.waves.direction_deg", "travel direction, degrees, any finite value"),
    ("water.waves.steepness", "crest sharpness Q, 0..1"),
    ("water.waves.speed", "metres per second, 0..1000; omitted: deep-water speed of the wavelength"),
    ("boat.specular", "boat highlight coefficient, 0..10"),
    ("boat.shininess", "boat Blinn-Phong exponent, 1..10000"),
    ("camera.eye", "eye position, metres"),
    ("camera.target", "point looked at, metres; differs from eye"),
    ("camera.fov_y_deg", "vertical field of view, 1..170"),
    ("camera.near", "near clip distance, metres, > 0"),
    ("camera.far", "far clip distance, metres, > near"),
    ("ssr.enabled", "trace screen-space reflections (false: sky only)"),
    ("ssr.method", "tracing method: \"linear\" (the seed), \"dda\" or \"hiz\""),
    ("ssr.resolution", "rays per pixel: \"full\", or \"half\" (one per 2x2 pixels, upsampled)"),
    ("ssr.max_steps", "linear march steps, 1..4096"),
    ("ssr.step_size", "march step, view-space metres, (0, 100]"),
    ("ssr.bias", "hit threshold, metres, (0, 100]"),
    ("ssr.refine", "binary-search refinement after the first hit"),
    ("ssr.refine_steps", "refinement steps, 0..64"),
    ("ssr.refine_bias", "refinement threshold, metres, (0, bias]"),
    ("ssr.thickness", "dda/hiz: assumed surface thickness, metres, (0, 100]"),
    ("ssr.stride", "dda: pixels per step, 1..64"),
    ("ssr.jitter", "dda: per-pixel start offset, fraction of the stride, 0..1"),
    ("ssr.max_iterations", "dda/hiz: loop iterations per ray, 1..8192"),
    ("ssr.hiz_start_steps", "hiz: single-texel steps before the traversal, 0..16"),
    ("ssr.fallback", "where the trace has no answer: \"none\" (the sky) or \"planar\" (a mirrored render of the boat)"),
    ("ssr.planar.scale", "planar fallback: probe resolution, fraction of the output's per axis, 0.125..1"),
    ("ssr.planar.margin", "planar fallback: frustum widening past each screen edge, fraction of the half-size, 0..2"),
    ("ssr.planar.steps", "planar fallback: march steps along the mirrored ray, 1..64"),
    ("ssr.planar.lookup", "planar fallback: \"ray\" (march the mirrored ray) or \"offset\" (the peers' normal offset)"),
    ("ssr.validation", "hit validation (off-screen, background, back-face, confidence, fades)"),
    ("ssr.exact", "dda/hiz: check hits against the triangles shown around them (after validation)"),
    ("ssr.reshade", "show each hit's specular as seen from the water point, not from the camera"),
];

const HEADER: &str = "\
# water-ssr scene file. Every table and every key is optional: what is left out keeps the
# built-in value shown here. Load with `water-ssr render --scene FILE.toml` (and view, compare).
# Colours are linear RGB. Values out of range are refused with the key's line.
";

const MODEL_FOOTER: &str = "
# A boat of your own instead of the built-in one (glTF .gltf/.glb or OBJ):
# [model]
# path = \"my-boat.glb\"  # relative to this file
# scale = 0.01          # model units to metres; omitted: fit the length to 6 m
# up = \"z\"              # \"y\" (default) or \"z\"
# draft = 0.5           # metres below the water; omitted: 10% of the length, at most half the height
# clip = \"auto\"         # what keeps water out of an open hull: \"auto\" (the hull's cross-section
#                       # below its rim), \"none\", or a mesh file (relative to this file, in the
#                       # model's own units and axes)
";

/// The built-in scene as a commented TOML scene file; loading it gives the built-in settings.
pub fn default_scene_toml() -> String {
    // Serializing plain data (finite numbers, strings, tables) cannot fail.
    let body = toml::to_string(&default_file()).unwrap_or_default();
    let mut out = String::from(HEADER);
    let mut section = String::new();
    for line in body.lines().filter(|l| !l.trim().is_empty()) {
        if let Some(name) = line.strip_prefix("[[").or_else(|| line.strip_prefix('[')) {
            section = name.trim_end_matches(']').to_owned();
            out.push('\n');
            out.push_str(line);
        } else if let Some((key, _)) = line.split_once(" = ") {
            let path = format!("{section}.{}", key.trim());
            match COMMENTS.iter().find(|(k, _)| *k == path) {
                Some((_, c)) => out.push_str(&format!("{line:<40} # {c}")),
                None => out.push_str(line),
            }
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out.push_str(MODEL_FOOTER);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_printed_key_has_a_comment() {
        let text = default_scene_toml();
        for line in text.lines().filter(|l| l.contains(" = ") && !l.starts_with('#')) {
            assert!(line.contains(" # "), "no comment on `{line}`");
        }
    }

    #[test]
    fn exact_keeps_the_shortest_decimal() {
        assert_eq!(exact(0.1), Some(0.1));
        assert_eq!(exact(0.1).unwrap() as f32, 0.1f32);
        assert_eq!(exact(3.7480001).unwrap() as f32, 3.7480001f32);
    }

    #[test]
    fn fallback_wave_is_deep_water() {
        assert_eq!(FALLBACK_WAVE, Wave::deep_water(0.1, 9.0, 0.0, 0.5));
        let w = WaterFile { waves: Some(vec![WaveFile::default()]), ..Default::default() };
        assert_eq!(w.apply(&WaterSettings { waves: Vec::new(), ..WaterSettings::default() }).waves, vec![FALLBACK_WAVE]);
    }

    #[test]
    fn locates_fields() {
        let text = "[sun]\nintensity = 2\n\n[[water.waves]]\namplitude = 1\n\n[[water.waves]]\nwavelength = -1\n";
        let (line, _) = line_column(text, locate(text, "water.waves[1].wavelength").unwrap());
        assert_eq!(line, 8);
        let (line, _) = line_column(text, locate(text, "sun.intensity").unwrap());
        assert_eq!(line, 2);
        assert_eq!(locate(text, "sky.ambient"), None);
    }
}
