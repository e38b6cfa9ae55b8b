//! Triangle meshes with per-vertex normals and colours, and a small builder.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// One mesh vertex as the GPU reads it (`boat.wgsl`, `VertexInput`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Object-space position, metres.
    pub position: [f32; 3],
    /// Object-space unit normal. Lighting is two-sided, so its sign does not matter.
    pub normal: [f32; 3],
    /// Albedo, linear RGB.
    pub color: [f32; 3],
}

/// An indexed triangle list.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Axis-aligned bounds `(min, max)`; `None` for an empty mesh.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let mut it = self.vertices.iter().map(|v| Vec3::from(v.position));
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p))))
    }

    /// Appends a quad strip grid of `nu` x `nv` cells over the parametric surface `f(u, v)`,
    /// `u, v` in [0, 1], with smooth normals from the grid's own faces.
    pub fn grid(&mut self, nu: u32, nv: u32, color: [f32; 3], f: impl Fn(f32, f32) -> Vec3) {
        let base = self.vertices.len() as u32;
        let (cols, rows) = (nu + 1, nv + 1);
        let points: Vec<Vec3> =
            (0..rows).flat_map(|j| (0..cols).map(move |i| (i, j))).map(|(i, j)| f(i as f32 / nu as f32, j as f32 / nv as f32)).collect();
        let mut normals = vec![Vec3::ZERO; points.len()];
        let mut indices = Vec::with_capacity((nu * nv * 6) as usize);
        for j in 0..nv {
            for i in 0..nu {
                let (a, b, c, d) = (j * cols + i, j * cols + i + 1, (j + 1) * cols + i + 1, (j + 1) * cols + i);
                for tri in [[a, b, c], [a, c, d]] {
                    let [p0, p1, p2] = tri.map(|k| points[k as usize]);
                    let n = (p1 - p0).cross(p2 - p0);
                    tri.iter().for_each(|&k| normals[k as usize] += n);
                    indices.extend(tri.map(|k| base + k));
                }
            }
        }
        self.vertices.extend(points.iter().zip(&normals).map(|(p, n)| Vertex {
            position: p.to_array(),
            normal: n.try_normalize().unwrap_or(Vec3::Y).to_array(),
            color,
        }));
        self.indices.extend(indices);
    }

    /// Appends a flat-shaded triangle.
    pub fn triangle(&mut self, a: Vec3, b: Vec3, c: Vec3, color: [f32; 3]) {
        let n = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::Y).to_array();
        let base = self.vertices.len() as u32;
        for p in [a, b, c] {
            self.vertices.push(Vertex { position: p.to_array(), normal: n, color });
        }
        self.indices.extend([base, base + 1, base + 2]);
    }

    /// Appends a flat-shaded quad `a b c d` (in order around its edge).
    pub fn quad(&mut self, a: Vec3, b: Vec3, c: Vec3, d: Vec3, color: [f32; 3]) {
        self.triangle(a, b, c, color);
        self.triangle(a, c, d, color);
    }

    /// Appends a fan of flat triangles from `center` around the open polyline `ring`.
    pub fn fan(&mut self, center: Vec3, ring: &[Vec3], color: [f32; 3]) {
        for w in ring.windows(2) {
            self.triangle(center, w[0], w[1], color);
        }
    }

    /// Appends an axis-aligned box with flat faces.
    pub fn cuboid(&mut self, lo: Vec3, hi: Vec3, color: [f32; 3]) {
        let p =
            |x: bool, y: bool, z: bool| Vec3::new(if x { hi.x } else { lo.x }, if y { hi.y } else { lo.y }, if z { hi.z } else { lo.z });
        let (f, t) = (false, true);
        self.quad(p(f, f, t), p(t, f, t), p(t, t, t), p(f, t, t), color);
        self.quad(p(t, f, f), p(f, f, f), p(f, t, f), p(t, t, f), color);
        self.quad(p(t, f, t), p(t, f, f), p(t, t, f), p(t, t, t), color);
        self.quad(p(f, f, f), p(f, f, t), p(f, t, t), p(f, t, f), color);
        self.quad(p(f, t, t), p(t, t, t), p(t, t, f), p(f, t, f), color);
        self.quad(p(f, f, f), p(t, f, f), p(t, f, t), p(f, f, t), color);
    }
}
