//! glTF 2.0 (`.gltf` + buffers, embedded data URIs, `.glb`) into a [`RawModel`].
//!
//! Order matters for refusing bad files cheaply: parse the JSON, refuse required extensions,
//! validate references, walk the node tree (cycle-safe), check the declared triangle and
//! vertex counts against the limits, and only then load buffers and decode images.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use glam::{Mat3, Mat4, Vec2, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::{Mode, Semantic};
use water_ssr::{BoatTexture, TextureImage, Wrap};

use crate::accessor::{self, Expect};
use crate::error::ModelErrorKind;
use crate::geometry::{triangulate, Part, RawModel};
use crate::read::{percent_decode, read_limited_as};
use crate::texture::{self, Budget};
use crate::Limits;

/// Deepest node hierarchy walked; deeper files are refused (real ones are far shallower).
const MAX_DEPTH: usize = 256;
/// Most node visits (instances included) walked.
const MAX_NODE_VISITS: usize = 100_000;
/// The glTF extensions implemented: a file may require these.
const SUPPORTED_EXTENSIONS: [&str; 1] = ["KHR_texture_transform"];

fn invalid(what: impl Into<String>, problem: impl Into<String>) -> ModelErrorKind {
    ModelErrorKind::Invalid { what: what.into(), problem: problem.into() }
}

/// Loads a glTF or GLB file's default scene; `base` is the folder for relative URIs.
pub fn load(bytes: &[u8], base: &Path, limits: &Limits) -> Result<RawModel, ModelErrorKind> {
    let gltf::Gltf { document: doc, blob } = parse(bytes)?;
    let mut raw = RawModel::default();
    for ext in doc.extensions_used() {
        if !doc.extensions_required().any(|r| r == ext) && !SUPPORTED_EXTENSIONS.contains(&ext) {
            raw.warnings.push(format!("the optional glTF extension `{ext}` is ignored"));
        }
    }
    let instances = instances(&doc)?;
    check_declared_sizes(&instances, limits)?;
    let buffers = load_buffers(&doc, blob, base, limits)?;
    let mut images = Images { doc: &doc, buffers: &buffers, base, limits, budget: Budget::default(), cache: HashMap::new() };
    for (node, mesh, matrix) in &instances {
        if node.skin().is_some() {
            raw.warnings.push(format!("node {} is skinned; its bind pose is drawn", node.index()));
        }
        for prim in mesh.primitives() {
            append_primitive(&mut raw, &prim, mesh.index(), *matrix, &buffers, &mut images, limits)?;
        }
    }
    raw.textures = images.cache.values().filter(|t| t.is_some()).count();
    if raw.mesh.indices.is_empty() {
        let detail = match raw.warnings.first() {
            _ if instances.is_empty() => ": its scene has no node with a mesh".to_owned(),
            Some(w) => format!(" ({w})"),
            None => String::new(),
        };
        return Err(ModelErrorKind::Empty(detail));
    }
    Ok(raw)
}

fn parse(bytes: &[u8]) -> Result<gltf::Gltf, ModelErrorKind> {
    let is_json = bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
    if !bytes.starts_with(b"glTF") && !is_json {
        return Err(ModelErrorKind::Gltf("it is neither binary glTF (no `glTF` magic at the start) nor glTF JSON".into()));
    }
    check_glb_header(bytes)?;
    let gltf = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| match e {
        gltf::Error::Binary(e) => ModelErrorKind::Gltf(format!("the GLB container is broken or truncated: {e}")),
        e => ModelErrorKind::Gltf(one_line(&e.to_string())),
    })?;
    if let Some(ext) = gltf.document.extensions_required().find(|e| !SUPPORTED_EXTENSIONS.contains(e)) {
        return Err(ModelErrorKind::UnsupportedExtension(ext.to_owned()));
    }
    let json = gltf.document.into_json();
    check_attribute_indices(&json)?;
    let document = match gltf::Document::from_json(json.clone()) {
        Ok(document) => document,
        Err(gltf::Error::Validation(errors)) if errors.iter().all(|(path, _)| is_bounds(&path.to_string())) => {
            // Accessor min/max are required by the spec but unused here, and often missing
            // from hand-made or converted files: accept those files.
            gltf::Document::from_json_without_validation(json)
        }
        Err(e) => return Err(ModelErrorKind::Gltf(one_line(&e.to_string()))),
    };
    Ok(gltf::Gltf { document, blob: gltf.blob })
}

/// The gltf crate subtracts the header size from the declared length unchecked (an
/// overflow panic in debug builds, found by fuzzing; gltf 1.4.1, binary.rs).
fn check_glb_header(bytes: &[u8]) -> Result<(), ModelErrorKind> {
    if !bytes.starts_with(b"glTF") {
        return Ok(());
    }
    let broken = |why: String| Err(ModelErrorKind::Gltf(format!("the GLB container is broken or truncated: {why}")));
    let Some(length) = bytes.get(8..12) else {
        return broken(format!("the file is {} bytes, shorter than the 12-byte GLB header", bytes.len()));
    };
    let length = u32::from_le_bytes([length[0], length[1], length[2], length[3]]);
    if length < 12 {
        return broken(format!("the header declares a total length of {length} bytes, less than the header itself"));
    }
    Ok(())
}

/// gltf-json's validation indexes the POSITION accessor without a bounds check (found by
/// fuzzing; gltf-json 1.4.1, mesh.rs), so attribute references are checked first.
fn check_attribute_indices(json: &gltf::json::Root) -> Result<(), ModelErrorKind> {
    let count = json.accessors.len();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            if let Some(index) = prim.attributes.values().map(|i| i.value()).find(|&i| i >= count) {
                return Err(invalid(
                    format!("mesh {m} primitive {p}"),
                    format!("refers to accessor {index}, but the file has {count} accessors"),
                ));
            }
        }
    }
    Ok(())
}

fn is_bounds(path: &str) -> bool {
    path.ends_with(".min") || path.ends_with(".max")
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

type Instance<'a> = (gltf::Node<'a>, gltf::Mesh<'a>, Mat4);

/// Every mesh instance of the default scene (or the first scene, or every root node when
/// the file has no scenes) with its world matrix.
fn instances(doc: &gltf::Document) -> Result<Vec<Instance<'_>>, ModelErrorKind> {
    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut is_child = vec![false; doc.nodes().len()];
            doc.nodes().flat_map(|n| n.children()).for_each(|c| is_child[c.index()] = true);
            doc.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    };
    let mut out = Vec::new();
    let mut path = Vec::new();
    let mut visits = 0;
    for root in roots {
        walk(root, Mat4::IDENTITY, &mut path, &mut visits, &mut out)?;
    }
    Ok(out)
}

fn walk<'a>(
    node: gltf::Node<'a>,
    parent: Mat4,
    path: &mut Vec<usize>,
    visits: &mut usize,
    out: &mut Vec<Instance<'a>>,
) -> Result<(), ModelErrorKind> {
    let what = || format!("node {}", node.index());
    if path.contains(&node.index()) {
        return Err(invalid(what(), "is its own ancestor: the node hierarchy has a cycle"));
    }
    if path.len() >= MAX_DEPTH {
        return Err(invalid(what(), format!("is nested deeper than {MAX_DEPTH} levels")));
    }
    *visits += 1;
    if *visits > MAX_NODE_VISITS {
        return Err(invalid(what(), format!("the node tree has more than {MAX_NODE_VISITS} node instances")));
    }
    let matrix = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
    if let Some(mesh) = node.mesh() {
        out.push((node.clone(), mesh, matrix));
    }
    path.push(node.index());
    for child in node.children() {
        walk(child, matrix, path, visits, out)?;
    }
    path.pop();
    Ok(())
}

/// Triangles and vertices a primitive declares, from accessor counts alone.
fn declared(prim: &gltf::Primitive) -> (u64, u64) {
    let vertices = prim.get(&Semantic::Positions).map_or(0, |a| a.count()) as u64;
    let n = prim.indices().map_or(vertices, |a| a.count() as u64);
    let triangles = match prim.mode() {
        Mode::Triangles => n / 3,
        Mode::TriangleStrip | Mode::TriangleFan => n.saturating_sub(2),
        _ => 0,
    };
    // Without normals every triangle gets its own three vertices.
    let vertices = if prim.get(&Semantic::Normals).is_some() { vertices } else { vertices.max(3 * triangles) };
    (triangles, if triangles == 0 { 0 } else { vertices })
}

fn check_declared_sizes(instances: &[Instance], limits: &Limits) -> Result<(), ModelErrorKind> {
    let (mut triangles, mut vertices) = (0u64, 0u64);
    for (_, mesh, _) in instances {
        for prim in mesh.primitives() {
            let (t, v) = declared(&prim);
            triangles = triangles.saturating_add(t);
            vertices = vertices.saturating_add(v);
            if triangles > limits.max_triangles {
                return Err(ModelErrorKind::TooLarge { what: "triangles", count: triangles, limit: limits.max_triangles });
            }
            if vertices > limits.max_vertices {
                return Err(ModelErrorKind::TooLarge { what: "vertices", count: vertices, limit: limits.max_vertices });
            }
        }
    }
    Ok(())
}

/// Bytes of a `data:` URI, or of a file relative to `base`.
fn read_uri(uri: &str, base: &Path, limits: &Limits, what: &str) -> Result<Vec<u8>, ModelErrorKind> {
    if uri.starts_with("data:") {
        let data = gltf::buffer::Data::from_source(gltf::buffer::Source::Uri(uri), None)
            .map_err(|e| invalid(what, format!("has a bad data URI: {}", one_line(&e.to_string()))))?;
        return Ok(data.0);
    }
    if let Some((scheme, _)) = uri.split_once(':').filter(|(s, _)| s.len() > 1 && !s.contains('/')) {
        return Err(invalid(what, format!("has the URI scheme `{scheme}:`; only relative file paths and data: URIs are supported")));
    }
    let rel = percent_decode(uri).ok_or_else(|| invalid(what, format!("has a URI `{uri}` whose %-escapes are not UTF-8")))?;
    let path = base.join(rel);
    read_limited_as(&path, limits.max_file_bytes, format!("{what} ({})", path.display()))
}

fn load_buffers(doc: &gltf::Document, mut blob: Option<Vec<u8>>, base: &Path, limits: &Limits) -> Result<Vec<Vec<u8>>, ModelErrorKind> {
    let mut buffers = Vec::new();
    for buffer in doc.buffers() {
        let what = format!("buffer {}", buffer.index());
        let declared = buffer.length() as u64;
        if declared > limits.max_file_bytes {
            return Err(ModelErrorKind::FileTooLarge { what, size: declared, limit: limits.max_file_bytes });
        }
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => {
                blob.take().ok_or_else(|| invalid(&what, "refers to the GLB binary chunk, which this file does not have"))?
            }
            gltf::buffer::Source::Uri(uri) => read_uri(uri, base, limits, &what)?,
        };
        if (data.len() as u64) < declared {
            return Err(invalid(
                &what,
                format!("has {} bytes of data but declares byteLength {declared}: the file is truncated", data.len()),
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// Decoded images by index, decoded on first use; `None` for an image that is missing or
/// cannot be decoded (warned about once).
struct Images<'a> {
    doc: &'a gltf::Document,
    buffers: &'a [Vec<u8>],
    base: &'a Path,
    limits: &'a Limits,
    budget: Budget,
    cache: HashMap<usize, Option<Arc<TextureImage>>>,
}

impl Images<'_> {
    fn get(&mut self, index: usize, warnings: &mut Vec<String>) -> Result<Option<Arc<TextureImage>>, ModelErrorKind> {
        if !self.cache.contains_key(&index) {
            let decoded = self.decode(index);
            let texture = texture::warn_unless_limit(
                decoded,
                warnings,
                "the parts using it are drawn without it (base colour factor and vertex colours only)",
            )?;
            self.cache.insert(index, texture);
        }
        Ok(self.cache[&index].clone())
    }

    fn decode(&mut self, index: usize) -> Result<Arc<TextureImage>, ModelErrorKind> {
        let json = &self.doc.as_json().images[index];
        let what = format!("image {index}");
        let bytes = match (&json.buffer_view, &json.uri) {
            (Some(view), _) => {
                let view = self.doc.views().nth(view.value()).ok_or_else(|| invalid(&what, "refers to a missing buffer view"))?;
                let buffer = &self.buffers[view.buffer().index()];
                let end = view.offset().checked_add(view.length());
                end.and_then(|end| buffer.get(view.offset()..end))
                    .ok_or_else(|| invalid(&what, format!("buffer view {} reaches past the end of its buffer", view.index())))?
                    .to_vec()
            }
            (None, Some(uri)) => read_uri(uri, self.base, self.limits, &what)?,
            (None, None) => return Err(invalid(&what, "has neither a uri nor a bufferView")),
        };
        let what = match &json.uri {
            Some(uri) if !uri.starts_with("data:") => format!("{what} (`{uri}`)"),
            _ => what,
        };
        texture::decode(&bytes, &what, self.limits, &mut self.budget)
    }
}

const VEC3_F32: Expect = Expect { dims: &[Dimensions::Vec3], types: &[DataType::F32], integers: false };
const UV: Expect = Expect { dims: &[Dimensions::Vec2], types: &[DataType::F32, DataType::U8, DataType::U16], integers: false };
const COLOR: Expect =
    Expect { dims: &[Dimensions::Vec3, Dimensions::Vec4], types: &[DataType::F32, DataType::U8, DataType::U16], integers: false };

fn vec3s(c: accessor::Components) -> Vec<Vec3> {
    c.values.chunks_exact(c.dims).map(|v| Vec3::new(v[0], v[1], v[2])).collect()
}

fn attribute(
    prim: &gltf::Primitive,
    semantic: Semantic,
    what: &str,
    buffers: &[Vec<u8>],
    expect: &Expect,
    count: usize,
) -> Result<Option<accessor::Components>, ModelErrorKind> {
    let Some(acc) = prim.get(&semantic) else { return Ok(None) };
    let what = format!("{what} {semantic:?} (accessor {})", acc.index());
    let c = accessor::read(&acc, buffers, &what, expect)?;
    if c.values.len() != count * c.dims {
        return Err(invalid(what, format!("has {} elements but POSITION has {count}", c.values.len() / c.dims)));
    }
    Ok(Some(c))
}

fn append_primitive(
    raw: &mut RawModel,
    prim: &gltf::Primitive,
    mesh: usize,
    matrix: Mat4,
    buffers: &[Vec<u8>],
    images: &mut Images,
    limits: &Limits,
) -> Result<(), ModelErrorKind> {
    let what = format!("mesh {mesh} primitive {}", prim.index());
    let Some(pos_acc) = prim.get(&Semantic::Positions) else {
        return Err(invalid(what, "has no POSITION attribute"));
    };
    let positions = vec3s(accessor::read(&pos_acc, buffers, &format!("{what} POSITION (accessor {})", pos_acc.index()), &VEC3_F32)?);
    let n = positions.len();
    let normals = attribute(prim, Semantic::Normals, &what, buffers, &VEC3_F32, n)?.map(vec3s);
    let indices = match prim.indices() {
        Some(acc) => accessor::read_indices(&acc, buffers, &format!("{what} indices (accessor {})", acc.index()))?,
        None => (0..n as u32).collect(),
    };
    let Some(indices) = triangulate(prim.mode(), indices) else {
        raw.warnings.push(format!("{what} draws {:?}, not triangles; it is skipped", prim.mode()));
        return Ok(());
    };
    if prim.morph_targets().next().is_some() {
        raw.warnings.push(format!("{what} has morph targets; the base shape is drawn"));
    }
    let colors = base_colors(prim, &what, n, buffers)?;
    let texture = base_color_texture(prim, &what, n, buffers, images, &mut raw.warnings)?;
    crate::geometry::check_finite(&what, &positions, normals.as_deref())?;
    let positions: Vec<Vec3> = positions.iter().map(|&p| matrix.transform_point3(p)).collect();
    let normal_matrix = Mat3::from_mat4(matrix);
    let normals = normals.filter(|_| normal_matrix.determinant().abs() > 1e-12).map(|ns| {
        let m = normal_matrix.inverse().transpose();
        ns.iter().map(|&v| m * v).collect::<Vec<_>>()
    });
    let texture = texture.as_ref().map(|(t, uvs)| (t, uvs.as_slice()));
    raw.append(
        &Part { what: &what, positions: &positions, normals: normals.as_deref(), colors: &colors, indices: &indices, texture },
        limits,
    )
}

/// Per-vertex albedo before the texture: base-colour factor × COLOR_0 (linear light).
fn base_colors(prim: &gltf::Primitive, what: &str, n: usize, buffers: &[Vec<u8>]) -> Result<Vec<Vec3>, ModelErrorKind> {
    let pbr = prim.material().pbr_metallic_roughness();
    let factor = Vec3::from_slice(&pbr.base_color_factor()[..3]);
    let mut colors = vec![factor; n];
    if let Some(c) = attribute(prim, Semantic::Colors(0), what, buffers, &COLOR, n)? {
        colors.iter_mut().zip(c.values.chunks_exact(c.dims)).for_each(|(col, v)| *col *= Vec3::new(v[0], v[1], v[2]));
    }
    Ok(colors)
}

/// The base-colour texture with its sampler's wrap modes, and each vertex's coordinate in
/// it with `KHR_texture_transform` applied (an affine map, so transforming the vertices is
/// the same as transforming every interpolated coordinate).
fn base_color_texture(
    prim: &gltf::Primitive,
    what: &str,
    n: usize,
    buffers: &[Vec<u8>],
    images: &mut Images,
    warnings: &mut Vec<String>,
) -> Result<Option<(BoatTexture, Vec<Vec2>)>, ModelErrorKind> {
    let Some(info) = prim.material().pbr_metallic_roughness().base_color_texture() else { return Ok(None) };
    let transform = info.texture_transform();
    let set = transform.as_ref().and_then(|t| t.tex_coord()).unwrap_or(info.tex_coord());
    let Some(uv) = attribute(prim, Semantic::TexCoords(set), what, buffers, &UV, n)? else {
        warnings.push(format!("{what} has a base-colour texture but no TEXCOORD_{set}; the texture is ignored"));
        return Ok(None);
    };
    let matrix = transform.map_or(glam::Affine2::IDENTITY, |t| uv_transform(t.offset(), t.rotation(), t.scale()));
    let uvs = uv.values.chunks_exact(2).map(|v| matrix.transform_point2(Vec2::new(v[0], v[1]))).collect();
    let sampler = info.texture().sampler();
    let wrap = |m: gltf::texture::WrappingMode| match m {
        gltf::texture::WrappingMode::ClampToEdge => Wrap::Clamp,
        gltf::texture::WrappingMode::MirroredRepeat => Wrap::Mirror,
        gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
    };
    let Some(image) = images.get(info.texture().source().index(), warnings)? else { return Ok(None) };
    Ok(Some((BoatTexture { image, wrap: [wrap(sampler.wrap_s()), wrap(sampler.wrap_t())] }, uvs)))
}

/// `KHR_texture_transform`'s matrix: translation × rotation × scale, the rotation turning
/// the coordinates counter-clockwise by `rotation` radians (the image clockwise) with v
/// pointing down, as the extension's specification writes it.
fn uv_transform(offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> glam::Affine2 {
    let (sin, cos) = rotation.sin_cos();
    let rotate = glam::Mat2::from_cols(Vec2::new(cos, -sin), Vec2::new(sin, cos));
    glam::Affine2::from_mat2_translation(rotate * glam::Mat2::from_diagonal(Vec2::from(scale)), Vec2::from(offset))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texture_transform_follows_the_extension() {
        // The specification's matrix, row by row: [cos sin ox; -sin cos oy] · diag(sx, sy).
        let m = uv_transform([0.5, 0.25], std::f32::consts::FRAC_PI_2, [2.0, 3.0]);
        let p = m.transform_point2(Vec2::new(1.0, 1.0));
        // u' = cos·2·1 + sin·3·1 + 0.5 = 3.5; v' = -sin·2·1 + cos·3·1 + 0.25 = -1.75.
        assert!((p - Vec2::new(3.5, -1.75)).abs().max_element() < 1e-5, "{p}");
        assert_eq!(uv_transform([0.0; 2], 0.0, [1.0; 2]), glam::Affine2::IDENTITY);
    }
}
