//! Typed errors, one per operation: loading a model, loading a scene file. Each displays as
//! one line that starts with the file it is about.

use std::path::PathBuf;

use thiserror::Error;

/// Loading a model failed. Displays as `FILE: problem`.
#[derive(Debug, Error)]
#[error("{}: {kind}", path.display())]
pub struct ModelError {
    /// The model file given by the user.
    pub path: PathBuf,
    /// What was wrong.
    pub kind: ModelErrorKind,
}

/// What was wrong with a model file (or a file it refers to, named in the message).
#[derive(Debug, Error)]
pub enum ModelErrorKind {
    /// The model, or a buffer, MTL or image file it refers to, could not be read.
    #[error("cannot read {what}: {source}")]
    Read {
        /// `the file`, or the referenced file, e.g. `buffer 0 (hull.bin)`.
        what: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A file is larger than [`crate::Limits::max_file_bytes`].
    #[error("{what} is {size} bytes, over the limit of {limit} bytes")]
    FileTooLarge {
        /// Which file.
        what: String,
        /// Its size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// The extension is not one of the supported formats.
    #[error("unknown model format `.{0}`: expected a .gltf, .glb or .obj file")]
    UnknownFormat(String),
    /// The glTF or GLB container or its JSON could not be parsed or failed validation.
    #[error("not a valid glTF 2.0 file: {0}")]
    Gltf(String),
    /// The file requires a glTF extension this loader does not implement.
    #[error("requires the glTF extension `{0}`, which is not supported (of the required extensions only KHR_texture_transform is; re-export without it, e.g. without Draco or meshopt compression)")]
    UnsupportedExtension(String),
    /// An OBJ file could not be parsed.
    #[error("not a valid OBJ file: line {line}: {message}")]
    Obj {
        /// 1-based line of the problem.
        line: usize,
        /// What tobj reported.
        message: String,
    },
    /// Some part of the file is structurally wrong: an accessor reading past its buffer, a
    /// wrong attribute type, a node cycle...
    #[error("{what}: {problem}")]
    Invalid {
        /// The part, e.g. `mesh 0 primitive 1 POSITION (accessor 3)`.
        what: String,
        /// The problem.
        problem: String,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("{what}: index {index} is out of range for {count} vertices")]
    IndexOutOfRange {
        /// The part.
        what: String,
        /// The bad index.
        index: u64,
        /// The number of vertices.
        count: usize,
    },
    /// A vertex position or normal is NaN or infinite.
    #[error("{what}: vertex {vertex} has a non-finite {attribute} {value:?}")]
    NonFinite {
        /// The part.
        what: String,
        /// Which vertex.
        vertex: usize,
        /// `position` or `normal`.
        attribute: &'static str,
        /// The value.
        value: [f32; 3],
    },
    /// The model has more triangles or vertices than [`crate::Limits`] allow.
    #[error("the model has at least {count} {what}, over the limit of {limit}")]
    TooLarge {
        /// `triangles` or `vertices`.
        what: &'static str,
        /// How many were found before stopping.
        count: u64,
        /// The limit.
        limit: u64,
    },
    /// A texture image is larger than [`crate::Limits`] allow.
    #[error("{what} is {width}x{height} pixels, over the limit of {limit} pixels{scope}")]
    TextureTooLarge {
        /// Which image.
        what: String,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The limit.
        limit: u64,
        /// ` per image` or ` for all textures together`.
        scope: &'static str,
    },
    /// A texture image could not be decoded.
    #[error("{what}: {message}")]
    Texture {
        /// Which image.
        what: String,
        /// The decoder's reason.
        message: String,
    },
    /// The model contains no triangles at all.
    #[error("the model has no triangles{0}")]
    Empty(String),
    /// The model's size is zero or not finite along some axis, so it cannot be placed.
    #[error("the model is degenerate: its bounding box is {0:?} (model units); it cannot be scaled to float")]
    Degenerate([f32; 3]),
    /// The water-clip mesh file named for a model could not be loaded; the error is the
    /// clip file's (the [`ModelError`]'s path is the clip file).
    #[error("{source} (the water clip of {})", model.display())]
    Clip {
        /// The model the clip was for.
        model: PathBuf,
        /// What was wrong with the clip file.
        source: Box<ModelErrorKind>,
    },
    /// A placement option is out of range.
    #[error("{option} {value} is not allowed: {allowed}")]
    Placement {
        /// `scale` or `draft`.
        option: &'static str,
        /// The value given.
        value: f32,
        /// What is allowed.
        allowed: &'static str,
    },
}

/// Loading a scene file failed. Displays as `FILE: problem` (or `FILE:LINE:COLUMN: problem`).
#[derive(Debug, Error)]
#[error("{}{kind}", path.display())]
pub struct SceneFileError {
    /// The scene file.
    pub path: PathBuf,
    /// What was wrong.
    pub kind: SceneFileErrorKind,
}

/// What was wrong with a scene file.
#[derive(Debug, Error)]
pub enum SceneFileErrorKind {
    /// The file could not be read.
    #[error(": cannot read the file: {0}")]
    Read(std::io::Error),
    /// The file is larger than a scene file can sensibly be.
    #[error(": the file is {size} bytes; a scene file may be at most {limit} bytes")]
    TooLarge {
        /// Its size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// TOML syntax, an unknown key or a value of the wrong type.
    #[error(":{line}:{column}: {message}{}", key.as_ref().map(|k| format!(" (at `{k}`)")).unwrap_or_default())]
    Parse {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong, e.g. ``unknown field `colour`, expected one of ...``.
        message: String,
        /// The source text at the error (a key or value), when one could be found.
        key: Option<String>,
    },
    /// A value is of the right type but outside what the renderer accepts.
    #[error("{}: {error}", at.map(|(line, column)| format!(":{line}:{column}")).unwrap_or_default())]
    Invalid {
        /// Line and column of the value in the file, when it was given there (a default can
        /// be refused too, e.g. the default `ssr.refine_bias` with a smaller `ssr.bias`).
        at: Option<(usize, usize)>,
        /// The field, its value and what is allowed.
        error: water_ssr::SettingsError,
    },
}
