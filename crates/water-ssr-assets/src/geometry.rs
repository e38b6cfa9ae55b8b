//! Turning checked triangle data from either loader into one `water_ssr::Mesh`.

use glam::{Vec2, Vec3};
use water_ssr::{BoatTexture, Mesh, MeshPart, Vertex};

use crate::error::ModelErrorKind;
use crate::Limits;

/// A model as read, in model space (node transforms applied), before placement.
#[derive(Debug, Default)]
pub struct RawModel {
    /// All parts merged.
    pub mesh: Mesh,
    /// Parts that contributed triangles.
    pub parts: usize,
    /// Texture images decoded.
    pub textures: usize,
    /// Non-fatal problems.
    pub warnings: Vec<String>,
}

/// One primitive or OBJ object, transformed to model space.
pub struct Part<'a> {
    /// Names the part in errors.
    pub what: &'a str,
    /// Positions.
    pub positions: &'a [Vec3],
    /// Per-vertex normals, if the file has them; otherwise flat normals are generated.
    pub normals: Option<&'a [Vec3]>,
    /// Albedo per vertex, linear RGB (same length as `positions`).
    pub colors: &'a [Vec3],
    /// Triangle list.
    pub indices: &'a [u32],
    /// The base-colour texture and its coordinates per vertex (same length as `positions`,
    /// already transformed), when the part is textured.
    pub texture: Option<(&'a BoatTexture, &'a [Vec2])>,
}

impl Part<'_> {
    fn uv(&self, vertex: usize) -> Vec2 {
        self.texture.map_or(Vec2::ZERO, |(_, uvs)| uvs[vertex])
    }
}

/// Refuses NaN or infinite positions and normals.
pub fn check_finite(what: &str, positions: &[Vec3], normals: Option<&[Vec3]>) -> Result<(), ModelErrorKind> {
    let bad = |attribute, (vertex, v): (usize, &Vec3)| ModelErrorKind::NonFinite {
        what: what.to_owned(),
        vertex,
        attribute,
        value: v.to_array(),
    };
    if let Some(p) = positions.iter().enumerate().find(|(_, p)| !p.is_finite()) {
        return Err(bad("position", p));
    }
    if let Some(n) = normals.and_then(|n| n.iter().enumerate().find(|(_, n)| !n.is_finite())) {
        return Err(bad("normal", n));
    }
    Ok(())
}

/// Refuses indices past the vertex count.
pub fn check_indices(what: &str, indices: &[u32], count: usize) -> Result<(), ModelErrorKind> {
    match indices.iter().find(|&&i| i as usize >= count) {
        Some(&index) => Err(ModelErrorKind::IndexOutOfRange { what: what.to_owned(), index: index.into(), count }),
        None => Ok(()),
    }
}

impl RawModel {
    /// Appends a checked part, refusing it if the model would exceed `limits`.
    pub fn append(&mut self, part: &Part, limits: &Limits) -> Result<(), ModelErrorKind> {
        check_finite(part.what, part.positions, part.normals)?;
        check_indices(part.what, part.indices, part.positions.len())?;
        let triangles = (self.mesh.triangle_count() + part.indices.len() / 3) as u64;
        if triangles > limits.max_triangles {
            return Err(ModelErrorKind::TooLarge { what: "triangles", count: triangles, limit: limits.max_triangles });
        }
        let added = if part.normals.is_some() { part.positions.len() } else { part.indices.len() / 3 * 3 };
        let vertices = (self.mesh.vertices.len() + added) as u64;
        if vertices > limits.max_vertices {
            return Err(ModelErrorKind::TooLarge { what: "vertices", count: vertices, limit: limits.max_vertices });
        }
        if part.indices.len() < 3 {
            return Ok(());
        }
        if let Some((_, uvs)) = part.texture {
            if uvs.len() != part.positions.len() {
                return Err(ModelErrorKind::Invalid {
                    what: part.what.to_owned(),
                    problem: format!("has {} texture coordinates for {} vertices", uvs.len(), part.positions.len()),
                });
            }
        }
        self.start_part(part.texture.map(|(t, _)| t));
        match part.normals {
            Some(normals) => self.append_smooth(part, normals),
            None => self.append_flat(part),
        }
        self.parts += 1;
        Ok(())
    }

    /// Starts a draw with `texture` at the end of the index list, unless the last one
    /// already uses it. Textures are shared by image and wrap modes, so parts with the same
    /// ones draw together.
    fn start_part(&mut self, texture: Option<&BoatTexture>) {
        let mesh = &mut self.mesh;
        let index = texture.map(|t| {
            let same = |known: &BoatTexture| std::sync::Arc::ptr_eq(&known.image, &t.image) && known.wrap == t.wrap;
            mesh.textures.iter().position(same).unwrap_or_else(|| {
                mesh.textures.push(t.clone());
                mesh.textures.len() - 1
            })
        });
        let current = mesh.parts.last().and_then(|p| p.texture);
        if current != index {
            mesh.parts.push(MeshPart { first_index: mesh.indices.len() as u32, texture: index });
        }
    }

    fn append_smooth(&mut self, part: &Part, normals: &[Vec3]) {
        let base = self.mesh.vertices.len() as u32;
        self.mesh
            .vertices
            .extend(part.positions.iter().zip(normals).zip(part.colors).enumerate().map(|(i, ((p, n), c))| vertex(*p, *n, *c, part.uv(i))));
        let whole = part.indices.len() / 3 * 3;
        self.mesh.indices.extend(part.indices[..whole].iter().map(|i| base + i));
    }

    /// glTF requires flat normals where a primitive has none: each triangle gets its own
    /// three vertices with the face normal.
    fn append_flat(&mut self, part: &Part) {
        for tri in part.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
            let (pa, pb, pc) = (part.positions[a], part.positions[b], part.positions[c]);
            let n = (pb - pa).cross(pc - pa);
            let base = self.mesh.vertices.len() as u32;
            for k in [a, b, c] {
                self.mesh.vertices.push(vertex(part.positions[k], n, part.colors[k], part.uv(k)));
            }
            self.mesh.indices.extend([base, base + 1, base + 2]);
        }
    }
}

fn vertex(p: Vec3, n: Vec3, c: Vec3, uv: Vec2) -> Vertex {
    let color = if c.is_finite() { c.clamp(Vec3::ZERO, Vec3::ONE) } else { Vec3::splat(0.7) };
    // A non-finite coordinate would sample differently on the GPU and in the reference.
    let uv = if uv.is_finite() { uv } else { Vec2::ZERO };
    Vertex { position: p.to_array(), normal: n.try_normalize().unwrap_or(Vec3::Y).to_array(), color: color.to_array(), uv: uv.to_array() }
}

/// Triangle-list indices for `count` vertices (or `indices`) drawn in `mode`; `None` for
/// modes without triangles.
pub fn triangulate(mode: gltf::mesh::Mode, indices: Vec<u32>) -> Option<Vec<u32>> {
    use gltf::mesh::Mode;
    match mode {
        Mode::Triangles => Some(indices),
        Mode::TriangleStrip => Some(
            (2..indices.len())
                .flat_map(|i| {
                    if i % 2 == 0 {
                        [indices[i - 2], indices[i - 1], indices[i]]
                    } else {
                        [indices[i - 1], indices[i - 2], indices[i]]
                    }
                })
                .collect(),
        ),
        Mode::TriangleFan => Some((2..indices.len()).flat_map(|i| [indices[0], indices[i - 1], indices[i]]).collect()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gltf::mesh::Mode;

    #[test]
    fn strips_and_fans_become_lists() {
        assert_eq!(triangulate(Mode::TriangleStrip, vec![0, 1, 2, 3]).unwrap(), vec![0, 1, 2, 2, 1, 3]);
        assert_eq!(triangulate(Mode::TriangleFan, vec![0, 1, 2, 3]).unwrap(), vec![0, 1, 2, 0, 2, 3]);
        assert!(triangulate(Mode::Lines, vec![0, 1]).is_none());
    }

    #[test]
    fn flat_normals_are_generated_per_face() {
        let mut raw = RawModel::default();
        let positions = [Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::Y];
        let colors = [Vec3::ONE; 4];
        let part = Part { what: "t", positions: &positions, normals: None, colors: &colors, indices: &[0, 1, 2, 0, 1, 3], texture: None };
        raw.append(&part, &Limits::default()).unwrap();
        assert_eq!(raw.mesh.vertices.len(), 6);
        assert_eq!(raw.mesh.vertices[0].normal, [0.0, -1.0, 0.0]);
        assert_eq!(raw.mesh.vertices[3].normal, [0.0, 0.0, 1.0]);
    }

    #[test]
    fn bad_parts_are_refused() {
        let mut raw = RawModel::default();
        let colors = [Vec3::ONE; 3];
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(f32::NAN, 0.0, 0.0)];
        let part = Part { what: "t", positions: &p, normals: None, colors: &colors, indices: &[0, 1, 2], texture: None };
        assert!(matches!(raw.append(&part, &Limits::default()), Err(ModelErrorKind::NonFinite { vertex: 2, .. })));
        let p = [Vec3::ZERO, Vec3::X, Vec3::Z];
        let part = Part { what: "t", positions: &p, normals: None, colors: &colors, indices: &[0, 1, 3], texture: None };
        assert!(matches!(raw.append(&part, &Limits::default()), Err(ModelErrorKind::IndexOutOfRange { index: 3, count: 3, .. })));
        let limits = Limits { max_triangles: 0, ..Limits::default() };
        let part = Part { what: "t", positions: &p, normals: None, colors: &colors, indices: &[0, 1, 2], texture: None };
        assert!(matches!(raw.append(&part, &limits), Err(ModelErrorKind::TooLarge { what: "triangles", .. })));
    }
}
