//! Wavefront OBJ (with its MTL files when present) into a [`RawModel`]. A missing or broken
//! MTL or diffuse texture file is a warning: the geometry is still usable (a texture over
//! the size limits is still refused).

use std::cell::RefCell;
use std::collections::HashMap;
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Vec2, Vec3};
use water_ssr::{BoatTexture, TextureImage, Wrap};

use crate::error::ModelErrorKind;
use crate::geometry::{Part, RawModel};
use crate::read::read_limited_as;
use crate::texture::{self, Budget};
use crate::Limits;

/// Grey for faces without a material.
const DEFAULT_ALBEDO: Vec3 = Vec3::splat(0.7);

/// Loads an OBJ file; `base` is its folder, where `mtllib` paths start.
pub fn load(bytes: &[u8], base: &Path, limits: &Limits) -> Result<RawModel, ModelErrorKind> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ModelErrorKind::Obj { line: line_of(bytes, e.valid_up_to()), message: "is not UTF-8 text".into() })?;
    prescan(text, limits)?;
    let warnings = RefCell::new(Vec::new());
    let material_dirs = RefCell::new(HashMap::new());
    let options = tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };
    let mut reader = SliceReader { data: bytes, pos: 0 };
    let loaded = tobj::load_obj_buf(&mut reader, &options, |p| load_mtl(base, p, limits, &warnings, &material_dirs));
    let (models, materials) =
        loaded.map_err(|e| ModelErrorKind::Obj { line: line_of(bytes, reader.pos.saturating_sub(1)), message: e.to_string() })?;
    let materials = materials.unwrap_or_default();
    let mut raw = RawModel { warnings: warnings.into_inner(), ..Default::default() };
    let mut textures = Textures { dirs: material_dirs.into_inner(), base, limits, budget: Budget::default(), cache: HashMap::new() };
    for (i, model) in models.iter().enumerate() {
        let what = if model.name.is_empty() || model.name == "unnamed_object" {
            format!("object {i}")
        } else {
            format!("object {i} `{}`", model.name)
        };
        append_model(&mut raw, &model.mesh, &what, materials.get(model.mesh.material_id.unwrap_or(usize::MAX)), &mut textures, limits)?;
    }
    raw.textures = textures.cache.values().filter(|t| t.is_some()).count();
    if raw.mesh.indices.is_empty() {
        return Err(ModelErrorKind::Empty(": it has no `f` face lines with three or more vertices".into()));
    }
    Ok(raw)
}

/// 1-based line holding byte `pos`.
fn line_of(bytes: &[u8], pos: usize) -> usize {
    bytes[..pos.min(bytes.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Counts declared vertices and triangles without allocating, so that an over-limit file
/// is refused before tobj builds it.
fn prescan(text: &str, limits: &Limits) -> Result<(), ModelErrorKind> {
    let (mut vertices, mut triangles) = (0u64, 0u64);
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => vertices += 1,
            Some("f") => triangles += (words.count() as u64).saturating_sub(2),
            _ => continue,
        }
        if vertices > limits.max_vertices {
            return Err(ModelErrorKind::TooLarge { what: "vertices", count: vertices, limit: limits.max_vertices });
        }
        if triangles > limits.max_triangles {
            return Err(ModelErrorKind::TooLarge { what: "triangles", count: triangles, limit: limits.max_triangles });
        }
    }
    Ok(())
}

/// An in-memory `BufRead` that remembers how far tobj read, to name the failing line.
struct SliceReader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Read for SliceReader<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = (&self.data[self.pos..]).read(buf)?;
        self.pos += n;
        Ok(n)
    }
}

impl BufRead for SliceReader<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        Ok(&self.data[self.pos..])
    }

    fn consume(&mut self, amt: usize) {
        self.pos = (self.pos + amt).min(self.data.len());
    }
}

fn load_mtl(
    base: &Path,
    rel: &Path,
    limits: &Limits,
    warnings: &RefCell<Vec<String>>,
    dirs: &RefCell<HashMap<String, PathBuf>>,
) -> tobj::MTLLoadResult {
    let path = base.join(rel);
    let warn = |msg: String| warnings.borrow_mut().push(msg);
    let bytes = read_limited_as(&path, limits.max_file_bytes, format!("the material file {}", path.display())).map_err(|e| {
        warn(format!("{e}; the model is drawn without its materials"));
        tobj::LoadError::OpenFileFailed
    })?;
    let result = tobj::load_mtl_buf(&mut bytes.as_slice());
    match &result {
        Ok((materials, _)) => {
            let dir = path.parent().map(Path::to_owned).unwrap_or_default();
            dirs.borrow_mut().extend(materials.iter().map(|m| (m.name.clone(), dir.clone())));
        }
        Err(e) => warn(format!("the material file {} is not valid MTL ({e}); the model is drawn without its materials", path.display())),
    }
    result
}

/// Diffuse textures by path, decoded on first use; `None` for a missing file (warned).
struct Textures<'a> {
    dirs: HashMap<String, PathBuf>,
    base: &'a Path,
    limits: &'a Limits,
    budget: Budget,
    cache: HashMap<PathBuf, Option<Arc<TextureImage>>>,
}

impl Textures<'_> {
    fn get(&mut self, material: &tobj::Material, warnings: &mut Vec<String>) -> Result<Option<Arc<TextureImage>>, ModelErrorKind> {
        let Some(name) = material.diffuse_texture.as_deref() else { return Ok(None) };
        let dir = self.dirs.get(&material.name).map_or(self.base, PathBuf::as_path);
        let path = dir.join(name);
        if !self.cache.contains_key(&path) {
            let what = format!("the texture {} of material `{}`", path.display(), material.name);
            let without = "the material's colour is used without it";
            let texture = match read_limited_as(&path, self.limits.max_file_bytes, what.clone()) {
                Ok(bytes) => texture::warn_unless_limit(texture::decode(&bytes, &what, self.limits, &mut self.budget), warnings, without)?,
                Err(ModelErrorKind::Read { source, .. }) if source.kind() == std::io::ErrorKind::NotFound => {
                    warnings.push(format!("{what} does not exist; {without}"));
                    None
                }
                Err(e) => texture::warn_unless_limit(Err(e), warnings, without)?,
            };
            self.cache.insert(path.clone(), texture);
        }
        Ok(self.cache[&path].clone())
    }
}

fn triples(v: &[f32]) -> Vec<Vec3> {
    v.chunks_exact(3).map(Vec3::from_slice).collect()
}

fn append_model(
    raw: &mut RawModel,
    mesh: &tobj::Mesh,
    what: &str,
    material: Option<&tobj::Material>,
    textures: &mut Textures,
    limits: &Limits,
) -> Result<(), ModelErrorKind> {
    let positions = triples(&mesh.positions);
    let n = positions.len();
    let normals = (mesh.normals.len() == mesh.positions.len()).then(|| triples(&mesh.normals));
    let albedo = material.and_then(|m| m.diffuse).map_or(DEFAULT_ALBEDO, Vec3::from);
    let mut colors = vec![albedo; n];
    if mesh.vertex_color.len() == mesh.positions.len() {
        colors.iter_mut().zip(triples(&mesh.vertex_color)).for_each(|(c, v)| *c *= v);
    }
    let mut texture = None;
    if let Some(material) = material {
        if let Some(image) = textures.get(material, &mut raw.warnings)? {
            if mesh.texcoords.len() == 2 * n {
                // OBJ's v runs up from the bottom of the image; the sampler's from the top.
                // MTL has no wrap modes: textures tile, as OBJ viewers draw them.
                let uvs: Vec<Vec2> = mesh.texcoords.chunks_exact(2).map(|t| Vec2::new(t[0], 1.0 - t[1])).collect();
                texture = Some((BoatTexture { image, wrap: [Wrap::Repeat; 2] }, uvs));
            } else {
                raw.warnings.push(format!("{what} has a textured material but no texture coordinates; the texture is ignored"));
            }
        }
    }
    let texture = texture.as_ref().map(|(t, uvs)| (t, uvs.as_slice()));
    raw.append(&Part { what, positions: &positions, normals: normals.as_deref(), colors: &colors, indices: &mesh.indices, texture }, limits)
}
