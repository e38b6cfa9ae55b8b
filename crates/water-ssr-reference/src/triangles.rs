//! World-space triangle meshes behind parry3d's BVH, for closest-hit ray casts.
//!
//! parry3d has its own glam (through glamx); points cross the boundary as plain arrays so
//! that the rest of the crate only sees the workspace's glam.

use glam::{Mat4, Vec2, Vec3};
use parry3d::math::Vector as PVec;
use parry3d::query::Ray;
use parry3d::shape::{CompositeShapeRef, TriMesh, TriMeshBuilderError};
use water_ssr::scene::MeshDraw;
use water_ssr::{BoatTexture, Mesh};

/// Building a [`Triangles`] failed.
#[derive(Debug, thiserror::Error)]
pub enum TrianglesError {
    /// An index points past the vertex list.
    #[error("{mesh}: triangle index {index} is out of range for {vertices} vertices")]
    IndexOutOfRange {
        /// Which mesh (`boat`, `water_clip`, `water`).
        mesh: &'static str,
        /// The offending index.
        index: u32,
        /// Number of vertices.
        vertices: usize,
    },
    /// The index list is not a whole number of triangles.
    #[error("{mesh}: {len} indices is not a multiple of 3")]
    Ragged {
        /// Which mesh.
        mesh: &'static str,
        /// Number of indices.
        len: usize,
    },
    /// parry3d refused the mesh.
    #[error("{mesh}: {source}")]
    Bvh {
        /// Which mesh.
        mesh: &'static str,
        /// parry3d's reason.
        source: TriMeshBuilderError,
    },
}

/// The closest intersection of a ray with a [`Triangles`] mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleHit {
    /// Distance along the (unit) ray direction.
    pub t: f32,
    /// Index of the triangle hit.
    pub triangle: u32,
    /// Barycentric weights of the triangle's three vertices at the hit point.
    pub barycentric: Vec3,
}

/// A triangle soup in world space with a bounding-volume hierarchy.
pub struct Triangles {
    mesh: TriMesh,
    positions: Vec<Vec3>,
    indices: Vec<[u32; 3]>,
}

impl Triangles {
    /// Builds the BVH; `None` when there are no triangles (nothing can be hit).
    pub fn new(mesh: &'static str, positions: Vec<Vec3>, indices: &[u32]) -> Result<Option<Self>, TrianglesError> {
        if indices.len() % 3 != 0 {
            return Err(TrianglesError::Ragged { mesh, len: indices.len() });
        }
        if let Some(&index) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(TrianglesError::IndexOutOfRange { mesh, index, vertices: positions.len() });
        }
        if indices.is_empty() {
            return Ok(None);
        }
        let tris: Vec<[u32; 3]> = indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let vertices = positions.iter().map(|p| PVec::new(p.x, p.y, p.z)).collect();
        let trimesh = TriMesh::new(vertices, tris.clone()).map_err(|source| TrianglesError::Bvh { mesh, source })?;
        Ok(Some(Self { mesh: trimesh, positions, indices: tris }))
    }

    /// The vertex indices of triangle `i`.
    pub fn triangle(&self, i: u32) -> [u32; 3] {
        self.indices[i as usize]
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether there are no triangles (never true for a built mesh).
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// The closest hit with `0 <= t < max_t` along `origin + t * dir` (`dir` of unit length).
    /// Triangles are two-sided.
    pub fn cast(&self, origin: Vec3, dir: Vec3, max_t: f32) -> Option<TriangleHit> {
        let ray = Ray::new(PVec::new(origin.x, origin.y, origin.z), PVec::new(dir.x, dir.y, dir.z));
        let (triangle, t) = CompositeShapeRef(&self.mesh).cast_local_ray(&ray, max_t, true)?;
        let [a, b, c] = self.indices[triangle as usize].map(|i| self.positions[i as usize]);
        Some(TriangleHit { t, triangle, barycentric: barycentric(origin + dir * t, a, b, c) })
    }
}

/// Barycentric weights of `p` (on the triangle's plane) in triangle `a b c`.
pub fn barycentric(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let (v0, v1, v2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (v0.dot(v0), v0.dot(v1), v1.dot(v1));
    let (d20, d21) = (v2.dot(v0), v2.dot(v1));
    let denom = d00 * d11 - d01 * d01;
    if denom.abs() <= f32::MIN_POSITIVE {
        return Vec3::new(1.0, 0.0, 0.0);
    }
    let v = (d11 * d20 - d01 * d21) / denom;
    let w = (d00 * d21 - d01 * d20) / denom;
    Vec3::new(1.0 - v - w, v, w)
}

/// A [`Mesh`] placed in the world: positions, normals (transformed as the GPU does, with the
/// inverse transpose), colours and texture coordinates per vertex, its draws (which
/// triangles use which texture) and its BVH.
pub struct WorldMesh {
    /// The triangles and their BVH.
    pub triangles: Triangles,
    normals: Vec<Vec3>,
    colors: Vec<Vec3>,
    uvs: Vec<Vec2>,
    draws: Vec<MeshDraw>,
    textures: Vec<BoatTexture>,
}

/// Position, shading normal and albedo at a point of a [`WorldMesh`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// Distance along the ray.
    pub t: f32,
    /// World position.
    pub position: Vec3,
    /// Interpolated normal, world space, not normalised (as the GPU interpolates it).
    pub normal: Vec3,
    /// Albedo, linear RGB: the interpolated vertex colour times the part's base-colour
    /// texture at the interpolated coordinate (bilinear at the base level: the GPU's
    /// trilinear lookup agrees where the texture is not minified).
    pub albedo: Vec3,
}

impl WorldMesh {
    /// `mesh` transformed by `model`; `None` for a mesh without triangles.
    pub fn new(name: &'static str, mesh: &Mesh, model: Mat4) -> Result<Option<Self>, TrianglesError> {
        let normal_model = model.inverse().transpose();
        let positions = mesh.vertices.iter().map(|v| model.transform_point3(Vec3::from(v.position))).collect();
        let Some(triangles) = Triangles::new(name, positions, &mesh.indices)? else { return Ok(None) };
        Ok(Some(Self {
            triangles,
            normals: mesh.vertices.iter().map(|v| normal_model.transform_vector3(Vec3::from(v.normal))).collect(),
            colors: mesh.vertices.iter().map(|v| Vec3::from(v.color)).collect(),
            uvs: mesh.vertices.iter().map(|v| Vec2::from(v.uv)).collect(),
            draws: mesh.draws(),
            textures: mesh.textures.clone(),
        }))
    }

    /// The texture of triangle `triangle`: that of the draw holding its first index.
    fn texture(&self, triangle: u32) -> Option<&BoatTexture> {
        let first = 3 * triangle;
        let draw = self.draws.partition_point(|d| d.indices.end <= first);
        self.draws.get(draw).and_then(|d| d.texture).map(|t| &self.textures[t])
    }

    /// The closest surface point along the ray, `t` in `[0, max_t)`.
    pub fn cast(&self, origin: Vec3, dir: Vec3, max_t: f32) -> Option<SurfacePoint> {
        let hit = self.triangles.cast(origin, dir, max_t)?;
        let idx = self.triangles.triangle(hit.triangle).map(|i| i as usize);
        let b = hit.barycentric;
        let lerp = |v: &[Vec3]| v[idx[0]] * b.x + v[idx[1]] * b.y + v[idx[2]] * b.z;
        let uv = self.uvs[idx[0]] * b.x + self.uvs[idx[1]] * b.y + self.uvs[idx[2]] * b.z;
        let texel = self.texture(hit.triangle).map_or(Vec3::ONE, |t| t.sample(uv));
        Some(SurfacePoint { t: hit.t, position: origin + dir * hit.t, normal: lerp(&self.normals), albedo: lerp(&self.colors) * texel })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_hits_a_triangle_with_its_barycentrics() {
        let tri = Triangles::new("test", vec![Vec3::ZERO, Vec3::X, Vec3::Y], &[0, 1, 2]).unwrap().unwrap();
        let hit = tri.cast(Vec3::new(0.25, 0.5, 2.0), -Vec3::Z, f32::MAX).unwrap();
        assert!((hit.t - 2.0).abs() < 1e-6);
        assert!((hit.barycentric - Vec3::new(0.25, 0.25, 0.5)).length() < 1e-6);
        assert!(tri.cast(Vec3::new(0.25, 0.5, 2.0), -Vec3::Z, 1.5).is_none(), "max_t must bound the hit");
        assert!(tri.cast(Vec3::new(0.8, 0.8, 2.0), -Vec3::Z, f32::MAX).is_none());
        assert!(tri.cast(Vec3::new(0.25, 0.5, -2.0), Vec3::Z, f32::MAX).is_some(), "triangles are two-sided");
    }

    #[test]
    fn the_hit_samples_its_parts_texture_at_the_interpolated_coordinate() {
        use std::sync::Arc;
        use water_ssr::{MeshPart, TextureImage, Vertex, Wrap};
        // Two triangles side by side (x in [0, 1] and [2, 3]); the second is textured with a
        // 2 x 1 image, black on the left half and white on the right, u running along x.
        let vertex = |x: f32, y: f32, u: f32| Vertex { position: [x, y, 0.0], normal: [0.0, 0.0, 1.0], color: [0.5; 3], uv: [u, 0.5] };
        let vertices = vec![vertex(0.0, 0.0, 0.0), vertex(1.0, 0.0, 1.0), vertex(0.0, 1.0, 0.0)];
        let vertices =
            [vertices.clone(), vertices.iter().map(|v| Vertex { position: [v.position[0] + 2.0, v.position[1], 0.0], ..*v }).collect()]
                .concat();
        let image = TextureImage::new(2, 1, vec![[0, 0, 0, 255], [255, 255, 255, 255]]).unwrap();
        let mesh = Mesh {
            vertices,
            indices: vec![0, 1, 2, 3, 4, 5],
            textures: vec![BoatTexture { image: Arc::new(image), wrap: [Wrap::Clamp; 2] }],
            parts: vec![MeshPart { first_index: 3, texture: Some(0) }],
        };
        let world = WorldMesh::new("boat", &mesh, Mat4::IDENTITY).unwrap().unwrap();
        let albedo = |x: f32| world.cast(Vec3::new(x, 0.1, 1.0), -Vec3::Z, f32::MAX).unwrap().albedo;
        assert_eq!(albedo(0.8), Vec3::splat(0.5), "untextured: the vertex colour");
        assert_eq!(albedo(2.1), Vec3::ZERO, "u = 0.1: the black texel");
        assert_eq!(albedo(2.8), Vec3::splat(0.5), "u = 0.8: the white texel times the vertex colour");
    }

    #[test]
    fn bad_indices_are_refused() {
        assert!(matches!(Triangles::new("boat", vec![Vec3::ZERO; 3], &[0, 1, 3]), Err(TrianglesError::IndexOutOfRange { index: 3, .. })));
        assert!(matches!(Triangles::new("boat", vec![Vec3::ZERO; 3], &[0, 1]), Err(TrianglesError::Ragged { .. })));
        assert!(Triangles::new("boat", vec![], &[]).unwrap().is_none());
    }
}
