//! Triangle meshes with per-vertex normals, colours and texture coordinates, optionally
//! textured part by part, and a small builder.

use std::ops::Range;

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use super::texture::BoatTexture;

/// One mesh vertex as the GPU reads it (`boat.wgsl`, `VertexInput`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Object-space position, metres.
    pub position: [f32; 3],
    /// Object-space unit normal. Lighting is two-sided, so its sign does not matter.
    pub normal: [f32; 3],
    /// Albedo, linear RGB; multiplied by the part's base-colour texture, if it has one.
    pub color: [f32; 3],
    /// Base-colour texture coordinate, origin at the image's top left (glTF's convention).
    /// Unused (any value) on untextured parts.
    pub uv: [f32; 2],
}

/// Where a textured part of a [`Mesh`] starts: the indices from `first_index` up to the
/// next part's `first_index` (or the end) use `texture`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeshPart {
    /// First index (a multiple of 3) of the part in [`Mesh::indices`].
    pub first_index: u32,
    /// Index into [`Mesh::textures`]; `None` (or an index past the end) for untextured.
    pub texture: Option<usize>,
}

/// One draw of a mesh: a range of its indices and the texture they use.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MeshDraw {
    /// Indices drawn, a whole number of triangles.
    pub indices: Range<u32>,
    /// Index into [`Mesh::textures`], checked to be in range; `None` for untextured.
    pub texture: Option<usize>,
}

/// An indexed triangle list, untextured unless `parts` says otherwise.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
    /// Base-colour textures, referred to by `parts`.
    pub textures: Vec<BoatTexture>,
    /// Where the texture changes along `indices`, in order; indices before the first part
    /// are untextured. Empty: the whole mesh is untextured (the built-in boat).
    pub parts: Vec<MeshPart>,
}

/// The angle between two faces' normals beyond which their shared edge is sharp
/// ([`Mesh::sharp_edges`]), degrees. A smooth surface's facets meet at a few degrees (the
/// built-in hull's at under 10); a box's at 90.
pub const SHARP_EDGE_DEGREES: f32 = 30.0;

/// [`Mesh::triangle_neighbours`] across an open edge: the surface ends there.
pub const NO_NEIGHBOUR: u32 = u32::MAX;
/// [`Mesh::triangle_neighbours`] across an edge shared by more than two triangles.
pub const MANY_NEIGHBOURS: u32 = u32::MAX - 1;

/// One edge of a mesh, its ends welded by position ([`Mesh::welded_edges`]).
struct WeldedEdge {
    /// The triangles that use it, each with its corner opposite the edge (0, 1, 2), in index
    /// order.
    uses: Vec<(u32, usize)>,
    /// Both ends weld to one point.
    degenerate: bool,
}

impl Mesh {
    /// For each triangle, the triangle across each of its edges, the edge opposite its first,
    /// second and third vertex in turn: [`NO_NEIGHBOUR`] at an open edge, [`MANY_NEIGHBOURS`]
    /// where more than two meet. Vertices are welded by position (to 10 µm), since meshes
    /// split them at colour, normal and texture seams. The trace's exact test walks the
    /// surface with it (`docs/method.md`, "Exact hits").
    pub fn triangle_neighbours(&self) -> Vec<[u32; 3]> {
        let mut out = vec![[NO_NEIGHBOUR; 3]; self.triangle_count()];
        for edge in self.welded_edges() {
            match edge.uses.as_slice() {
                [_] => {}
                [(t0, k0), (t1, k1)] => {
                    out[*t0 as usize][*k0] = *t1;
                    out[*t1 as usize][*k1] = *t0;
                }
                many => {
                    for (t, k) in many {
                        out[*t as usize][*k] = MANY_NEIGHBOURS;
                    }
                }
            }
        }
        out
    }

    /// The mesh's sharp edges once each, as pairs of vertex indices for a line list: where
    /// the surface ends, where more than two faces meet, and where two faces meet at more
    /// than [`SHARP_EDGE_DEGREES`] (whichever way each is wound). Vertices are welded by
    /// position as in [`Self::triangle_neighbours`], so an edge split at a seam counts once;
    /// indices past the vertices and edges of zero length are left out. Only there can a face
    /// seen edge-on end without a neighbour that goes on covering the texels behind it: the
    /// planar probe draws these edges so that such a face still marks the texels it crosses
    /// (`docs/method.md`, "The planar fallback").
    pub fn sharp_edges(&self) -> Vec<u32> {
        let at = |i: u32| Vec3::from(self.vertices[i as usize].position);
        let triangle = |t: u32| &self.indices[3 * t as usize..3 * t as usize + 3];
        let normal = |t: u32| {
            let tri = triangle(t);
            (at(tri[1]) - at(tri[0])).cross(at(tri[2]) - at(tri[0])).normalize_or_zero()
        };
        let smooth_cos = SHARP_EDGE_DEGREES.to_radians().cos();
        let sharp = |edge: &WeldedEdge| match edge.uses.as_slice() {
            [(a, _), (b, _)] => normal(*a).dot(normal(*b)).abs() < smooth_cos,
            _ => true,
        };
        self.welded_edges()
            .into_iter()
            .filter(|edge| !edge.degenerate && sharp(edge))
            .flat_map(|edge| {
                // The ends as the first triangle using the edge lists them.
                let (t, k) = edge.uses[0];
                let tri = triangle(t);
                [tri[(k + 1) % 3], tri[(k + 2) % 3]]
            })
            .collect()
    }

    /// Every edge of the mesh once, its ends welded by position to 10 µm (meshes split
    /// vertices at colour, normal and texture seams), in the order first met: triangle by
    /// triangle, the edges opposite the third, first and second corner (the edges from the
    /// first vertex to the second, the second to the third, the third to the first).
    /// Triangles with an index past the vertices are left out.
    fn welded_edges(&self) -> Vec<WeldedEdge> {
        use std::collections::HashMap;
        let key = |i: u32| self.vertices.get(i as usize).map(|v| v.position.map(|c| (c * 1e5).round() as i64));
        let mut slots = HashMap::new();
        let mut edges: Vec<WeldedEdge> = Vec::new();
        for (t, tri) in self.indices.chunks_exact(3).enumerate() {
            let (Some(a), Some(b), Some(c)) = (key(tri[0]), key(tri[1]), key(tri[2])) else { continue };
            let keys = [a, b, c];
            for corner in [2, 0, 1] {
                let (p, q) = (keys[(corner + 1) % 3], keys[(corner + 2) % 3]);
                let slot = *slots.entry(if p <= q { (p, q) } else { (q, p) }).or_insert_with(|| {
                    edges.push(WeldedEdge { uses: Vec::new(), degenerate: p == q });
                    edges.len() - 1
                });
                edges[slot].uses.push((t as u32, corner));
            }
        }
        edges
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The draws that cover every triangle once, in index order: each part's range (its
    /// start rounded down to a whole triangle, and never before the previous part's start,
    /// so that parts out of order or past the end cannot overlap or overrun), with empty
    /// ranges dropped and neighbours of the same texture merged.
    pub fn draws(&self) -> Vec<MeshDraw> {
        let end = (self.indices.len() / 3 * 3) as u32;
        let mut draws: Vec<MeshDraw> = Vec::new();
        let mut start = 0;
        let mut texture = None;
        let starts = self.parts.iter().map(|p| (p.first_index, p.texture)).chain([(end, None)]);
        for (first, next_texture) in starts {
            let first = (first / 3 * 3).clamp(start, end);
            if first > start {
                match draws.last_mut() {
                    Some(last) if last.texture == texture => last.indices.end = first,
                    _ => draws.push(MeshDraw { indices: start..first, texture }),
                }
            }
            start = first;
            texture = next_texture.filter(|&t| t < self.textures.len());
        }
        draws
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
            uv: [0.0; 2],
        }));
        self.indices.extend(indices);
    }

    /// Appends a flat-shaded triangle.
    pub fn triangle(&mut self, a: Vec3, b: Vec3, c: Vec3, color: [f32; 3]) {
        let n = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::Y).to_array();
        let base = self.vertices.len() as u32;
        for p in [a, b, c] {
            self.vertices.push(Vertex { position: p.to_array(), normal: n, color, uv: [0.0; 2] });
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

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::scene::texture::TextureImage;

    #[test]
    fn sharp_edges_are_the_outline_folds_and_branches_listed_once() {
        let at = |m: &Mesh, i: u32| Vec3::from(m.vertices[i as usize].position);
        let sorted_ends = |m: &Mesh| {
            let mut ends: Vec<[[i32; 3]; 2]> = m
                .sharp_edges()
                .chunks_exact(2)
                .map(|e| {
                    let mut pair = [at(m, e[0]), at(m, e[1])].map(|p| p.to_array().map(|c| (c * 10.0).round() as i32));
                    pair.sort();
                    pair
                })
                .collect();
            ends.sort();
            ends
        };
        // A flat quad of two triangles through copies of its vertices: its four sides, not
        // the diagonal, and each once.
        let mut quad = Mesh::default();
        let (a, b, c, d) = (Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y);
        quad.quad(a, b, c, d, [1.0; 3]);
        let ends = sorted_ends(&quad);
        assert_eq!(ends.len(), 4, "{ends:?}");
        assert!(!ends.contains(&[[0, 0, 0], [10, 10, 0]]), "the flat diagonal is not sharp: {ends:?}");
        // A cube: its 12 edges, not the face diagonals.
        let mut cube = Mesh::default();
        cube.cuboid(Vec3::ZERO, Vec3::ONE, [1.0; 3]);
        assert_eq!(sorted_ends(&cube).len(), 12);
        // The quad folded along the diagonal (d turned about it) by 20 degrees stays smooth
        // there; by 40 it is sharp.
        for (degrees, sharp) in [(20.0f32, false), (40.0, true)] {
            let foot = Vec3::new(0.5, 0.5, 0.0);
            let (sin, cos) = degrees.to_radians().sin_cos();
            let fold = foot + (d - foot) * cos + Vec3::Z * (d - foot).length() * sin;
            let mut folded = Mesh::default();
            folded.triangle(a, b, c, [1.0; 3]);
            folded.triangle(a, c, fold, [1.0; 3]);
            assert_eq!(sorted_ends(&folded).len(), if sharp { 5 } else { 4 }, "folded by {degrees} degrees");
        }
        // Indices past the vertices and degenerate edges are left out.
        let broken = Mesh { indices: vec![0, 0, 99], ..quad.clone() };
        assert!(broken.sharp_edges().is_empty());
    }

    #[test]
    fn neighbours_join_split_vertices_and_mark_open_and_shared_edges() {
        // A quad of two flat triangles (a b c, a c d): its vertices are not shared, so only
        // welding by position finds the diagonal a-c.
        let mut quad = Mesh::default();
        let (a, b, c, d) = (Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y);
        quad.quad(a, b, c, d, [1.0; 3]);
        assert_eq!(quad.vertices.len(), 6);
        // Edges opposite each vertex: (b c), (c a), (a b) in the first; (c d), (d a), (a c) in the second.
        assert_eq!(quad.triangle_neighbours(), [[NO_NEIGHBOUR, 1, NO_NEIGHBOUR], [NO_NEIGHBOUR, NO_NEIGHBOUR, 0]]);

        // A closed box: every edge has exactly one neighbour, and the relation is mutual.
        let mut cube = Mesh::default();
        cube.cuboid(Vec3::ZERO, Vec3::ONE, [1.0; 3]);
        let n = cube.triangle_neighbours();
        for (t, across) in n.iter().enumerate() {
            for &u in across {
                assert!((u as usize) < n.len(), "triangle {t}: {across:?}");
                assert!(n[u as usize].contains(&(t as u32)), "triangle {t} and {u} must be neighbours both ways");
            }
        }

        // A third triangle on the diagonal: that edge joins more than two.
        quad.triangle(a, c, Vec3::Z, [1.0; 3]);
        let n = quad.triangle_neighbours();
        assert_eq!((n[0][1], n[1][2], n[2][2]), (MANY_NEIGHBOURS, MANY_NEIGHBOURS, MANY_NEIGHBOURS));
        assert_eq!(Mesh::default().triangle_neighbours(), Vec::<[u32; 3]>::new());
    }

    #[test]
    fn parts_become_draws_that_cover_every_triangle_once() {
        let mut mesh = Mesh::default();
        mesh.cuboid(Vec3::ZERO, Vec3::ONE, [1.0; 3]);
        let n = mesh.indices.len() as u32;
        assert_eq!(mesh.draws(), [MeshDraw { indices: 0..n, texture: None }], "untextured: one draw");
        mesh.textures.push(BoatTexture { image: Arc::new(TextureImage::white()), wrap: Default::default() });
        let part = |first_index, texture| MeshPart { first_index, texture };
        // Out of order, unaligned, past the end, a missing texture, a repeated texture.
        mesh.parts = vec![part(6, Some(0)), part(13, Some(0)), part(3, None), part(24, Some(7)), part(30, Some(0)), part(999, None)];
        let draw = |indices: Range<u32>, texture| MeshDraw { indices, texture };
        assert_eq!(mesh.draws(), [draw(0..6, None), draw(6..12, Some(0)), draw(12..30, None), draw(30..n, Some(0))]);
    }
}
