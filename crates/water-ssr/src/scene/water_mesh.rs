//! The water's triangles for one view (`docs/method.md`, "The water mesh").
//!
//! [`WaterMeshKind::Projected`] is a projected grid (Johanson 2004): a grid uniform on the
//! screen, each vertex the point of the plane y = 0 its eye ray meets, so every cell covers
//! about `cell_pixels` x `cell_pixels` pixels from the boat to the horizon and nothing outside
//! the view is drawn. [`WaterMeshKind::Fixed`] is the older world-space grid of
//! [`super::water_grid`], kept for comparison.
//!
//! The GPU builds the same vertices in its vertex shader from the vertex index and the few
//! numbers of [`MeshUniform`] (`shaders/water_mesh.wgsl`, the same formulas in the same
//! order); the CPU builds them with [`MeshView::mesh`] for the reference and the tests.
//!
//! Each vertex carries the world size of its cell. Waves shorter than about two cells cannot
//! be sampled by the mesh and fade out of the displacement ([`crate::waves::fade`]); the
//! per-pixel normal keeps them (Bruneton et al. 2010). The GPU, the floating boat and the
//! reference tracer all take their surface from here, so they agree on what was drawn.

use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec3};

use crate::camera::Camera;
use crate::settings::{WaterMeshKind, WaterSettings};
use crate::waves;

/// Widest band, in NDC units on each side, that the projected grid reaches past the screen
/// so that waves displaced inward still cover its edges.
pub const MAX_MARGIN: f32 = 0.5;

/// Eye height, in metres above the mean water level, under which the projected grid gives
/// way to the fixed grid: a grid projected from the plane itself degenerates.
pub const MIN_PROJECTED_EYE_HEIGHT: f32 = 0.05;

/// One water vertex, as `water_mesh.wgsl` builds it on the GPU (`struct MeshVertex`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshVertex {
    /// Undisplaced position on the plane y = 0 (world x, z).
    pub rest: [f32; 2],
    /// World size of the vertex's cell in metres: waves shorter than two cells fade out of
    /// its displacement. Zero means no fading.
    pub cell: f32,
}

/// Values of [`MeshUniform::kind`]; the WGSL constants of the same names are generated from
/// these ([`crate::shaders::constants`]).
pub mod mesh_kind {
    /// The projected grid.
    pub const PROJECTED: u32 = 0;
    /// The fixed grid.
    pub const FIXED: u32 = 1;
    /// Every kind, with its WGSL name.
    pub const ALL: [(&str, u32); 2] = [("MESH_PROJECTED", PROJECTED), ("MESH_FIXED", FIXED)];
}

/// `struct Mesh` in `water_mesh.wgsl`: what the vertex shader needs to build every vertex of
/// a [`MeshView`] from its index.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshUniform {
    /// Projected: the eye (xyz).
    pub eye: [f32; 4],
    /// Projected: the camera's unit forward, right and up axes (xyz).
    pub forward: [f32; 4],
    /// See `forward`.
    pub right: [f32; 4],
    /// See `forward`.
    pub up: [f32; 4],
    /// Projected: tan of half the horizontal and vertical fields of view, the reach in
    /// metres, unused.
    pub tan_reach: [f32; 4],
    /// Projected: NDC x of the first and last columns, NDC y of the first and last rows.
    pub range: [f32; 4],
    /// Fixed: the spacing constants `k` and `w` of [`super::water_grid`], unused, unused.
    pub spread: [f32; 4],
    /// Cells per row.
    pub columns: u32,
    /// Rows of cells.
    pub rows: u32,
    /// [`mesh_kind`].
    pub kind: u32,
    /// Padding to 16 bytes.
    pub _pad: u32,
}

/// Cells across and down a row-major grid of `(columns + 1) * (rows + 1)` vertices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridShape {
    /// Cells per row.
    pub columns: u32,
    /// Rows of cells.
    pub rows: u32,
}

impl GridShape {
    /// Vertices of the grid.
    pub fn vertex_count(self) -> usize {
        (self.columns as usize + 1) * (self.rows as usize + 1)
    }

    /// Indices of the grid's triangles, two per cell, row after row: the first `k` rows' are
    /// a prefix of any taller grid's of the same width.
    pub fn index_count(self) -> usize {
        self.columns as usize * self.rows as usize * 6
    }

    /// The triangles, three indices each, in [`Self::index_count`] order.
    pub fn indices(self) -> Vec<u32> {
        let (n, stride) = (self.columns, self.columns + 1);
        let mut indices = Vec::with_capacity(self.index_count());
        for j in 0..self.rows {
            for i in 0..n {
                let a = j * stride + i;
                let (b, c, d) = (a + 1, a + stride + 1, a + stride);
                indices.extend([a, d, c, a, c, b]);
            }
        }
        indices
    }
}

/// The water mesh of one view: vertices and the grid they form.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterMesh {
    /// `shape.vertex_count()` vertices, row after row.
    pub vertices: Vec<MeshVertex>,
    /// The grid the vertices form ([`GridShape::indices`]).
    pub shape: GridShape,
}

/// How the water is meshed for a camera and target size: the projected grid's projector, or
/// the fixed grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeshView {
    /// The fixed world-space grid.
    Fixed {
        /// Cells per side.
        resolution: u32,
        /// Half the side, metres.
        extent: f32,
    },
    /// The projected grid.
    Projected(Projector),
}

impl MeshView {
    /// The mesh `water` asks for, seen by `camera` on a `size` target. A projected grid
    /// falls back to the fixed one when the eye is within [`MIN_PROJECTED_EYE_HEIGHT`] of
    /// the mean water level or below it.
    pub fn new(water: &WaterSettings, camera: &Camera, size: (u32, u32)) -> Self {
        let fixed = Self::Fixed { resolution: water.grid_resolution, extent: water.extent };
        match water.mesh {
            WaterMeshKind::Fixed => fixed,
            WaterMeshKind::Projected if camera.eye.y < MIN_PROJECTED_EYE_HEIGHT => fixed,
            WaterMeshKind::Projected => Self::Projected(Projector::new(water, camera, size)),
        }
    }

    /// The largest grid this kind of mesh takes at `size`: GPU buffers of this shape hold
    /// every view's mesh.
    pub fn capacity(&self) -> GridShape {
        match *self {
            Self::Fixed { resolution, .. } => GridShape { columns: resolution, rows: resolution },
            Self::Projected(p) => GridShape { columns: p.columns, rows: p.max_rows },
        }
    }

    /// The mesh's vertices and shape.
    pub fn mesh(&self) -> WaterMesh {
        match *self {
            Self::Fixed { resolution, extent } => {
                let grid = super::water_grid(resolution, extent);
                let vertices = grid.positions.iter().map(|r| MeshVertex { rest: r.to_array(), cell: 0.0 }).collect();
                WaterMesh { vertices, shape: self.shape() }
            }
            Self::Projected(p) => p.mesh(),
        }
    }

    /// The uniform from which the GPU builds this mesh's vertices.
    pub fn uniform(&self) -> MeshUniform {
        match *self {
            Self::Fixed { resolution, extent } => {
                let (k, w) = super::water_grid::spread_constants(extent);
                MeshUniform {
                    spread: [k, w, 0.0, 0.0],
                    columns: resolution,
                    rows: resolution,
                    kind: mesh_kind::FIXED,
                    ..MeshUniform::zeroed()
                }
            }
            Self::Projected(p) => MeshUniform {
                eye: p.eye.extend(0.0).to_array(),
                forward: p.forward.extend(0.0).to_array(),
                right: p.right.extend(0.0).to_array(),
                up: p.up.extend(0.0).to_array(),
                tan_reach: [p.tan_half.x, p.tan_half.y, p.reach, 0.0],
                range: [p.x_range.x, p.x_range.y, p.y_range.x, p.y_range.y],
                spread: [0.0; 4],
                columns: p.columns,
                rows: p.rows,
                kind: mesh_kind::PROJECTED,
                _pad: 0,
            },
        }
    }

    /// This view's grid: what to draw of the [`Self::capacity`] grid's indices.
    pub fn shape(&self) -> GridShape {
        match *self {
            Self::Fixed { resolution, .. } => GridShape { columns: resolution, rows: resolution },
            Self::Projected(p) => p.shape(),
        }
    }

    /// World size of the cell at rest position `xz` (0 for the fixed grid, which does not
    /// fade its waves): what the floating boat samples the waves with.
    pub fn cell_at(&self, xz: Vec2) -> f32 {
        match self {
            Self::Fixed { .. } => 0.0,
            Self::Projected(p) => p.cell_at(xz),
        }
    }
}

/// The projected grid's projector: the camera's eye and axes, and the screen rectangle (in
/// NDC, widened by margins) that the grid spans this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projector {
    eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    /// tan of half the horizontal and vertical fields of view.
    tan_half: Vec2,
    /// Greatest view depth the water reaches, metres.
    reach: f32,
    /// NDC x of the first and last columns.
    x_range: Vec2,
    /// NDC y of the first (bottom) and last rows.
    y_range: Vec2,
    columns: u32,
    rows: u32,
    max_rows: u32,
}

impl Projector {
    fn new(water: &WaterSettings, camera: &Camera, size: (u32, u32)) -> Self {
        let (w, h) = (size.0.max(1) as f32, size.1.max(1) as f32);
        let forward = (camera.target - camera.eye).normalize();
        // The look-at camera's right axis is always horizontal (`Camera::view`).
        let inv_view = camera.view().inverse();
        let right = inv_view.transform_vector3(Vec3::X).normalize();
        let up = inv_view.transform_vector3(Vec3::Y).normalize();
        let tan_y = (camera.fov_y_deg.to_radians() * 0.5).tan();
        let tan_half = Vec2::new(tan_y * w / h, tan_y);
        let cell = water.cell_pixels.max(1.0);
        let columns = (w / cell).ceil().max(1.0) as u32;
        let row_step = 2.0 * cell / h;
        let max_rows = ((2.0 + 2.0 * MAX_MARGIN) / row_step).ceil() as u32;
        let mut p = Self {
            eye: camera.eye,
            forward,
            right,
            up,
            tan_half,
            reach: water.extent.min(camera.far * 0.99),
            x_range: Vec2::ZERO,
            y_range: Vec2::ZERO,
            columns,
            rows: 0,
            max_rows,
        };
        // The mesh may move each rest point this far (horizontally and vertically together).
        let reach_of_waves: f32 = waves::wave_terms(&water.waves).iter().map(|t| t.amplitude * (1.0 + t.q)).sum();
        let margin = p.margins(reach_of_waves);
        p.x_range = Vec2::new(-1.0 - margin.x, 1.0 + margin.x);
        let bottom = -1.0 - margin.y;
        let top = p.ndc_y_at_reach().min(1.0 + margin.y);
        if top > bottom {
            p.rows = (((top - bottom) / row_step).ceil() as u32).clamp(1, max_rows);
            p.y_range = Vec2::new(bottom, top);
        }
        p
    }

    /// NDC margins past the screen's edges that cover a displacement of `reach` metres at
    /// the nearest visible water: there a point moves furthest on screen.
    fn margins(&self, reach: f32) -> Vec2 {
        let dir_y = self.ray(Vec2::new(0.0, -1.0)).y;
        let nearest = if dir_y < 0.0 { self.eye.y / -dir_y } else { self.reach };
        let nearest = nearest.max(self.eye.y.min(1.0)).max(1e-3);
        (Vec2::splat(reach / nearest) / self.tan_half).min(Vec2::splat(MAX_MARGIN))
    }

    /// NDC y of the row where the plane's view depth reaches [`Self::reach`]: the far edge
    /// of the water, a horizontal line because the camera has no roll.
    fn ndc_y_at_reach(&self) -> f32 {
        let slope = self.tan_half.y * self.up.y;
        if slope <= 1e-6 {
            return f32::INFINITY;
        }
        (-self.eye.y / self.reach - self.forward.y) / slope
    }

    /// The eye ray through `ndc`, scaled to unit view depth.
    fn ray(&self, ndc: Vec2) -> Vec3 {
        self.forward + self.right * (ndc.x * self.tan_half.x) + self.up * (ndc.y * self.tan_half.y)
    }

    /// Where the ray through `ndc` meets y = 0, or, for rays that meet it beyond the reach
    /// or never, the point below the ray at the reach.
    fn rest(&self, ndc: Vec2) -> Vec2 {
        let dir = self.ray(ndc);
        let depth = if dir.y < 0.0 { (self.eye.y / -dir.y).min(self.reach) } else { self.reach };
        Vec2::new(self.eye.x + dir.x * depth, self.eye.z + dir.z * depth)
    }

    /// NDC steps between neighbouring columns and rows.
    fn steps(&self) -> Vec2 {
        let rows = self.rows.max(1) as f32;
        Vec2::new((self.x_range.y - self.x_range.x) / self.columns as f32, (self.y_range.y - self.y_range.x) / rows)
    }

    /// The longer side of the cell whose corner is at `ndc`, metres.
    fn cell_at_ndc(&self, ndc: Vec2) -> f32 {
        let step = self.steps();
        let here = self.rest(ndc);
        let across = self.rest(ndc + Vec2::new(step.x, 0.0)).distance(here);
        let down = self.rest(ndc + Vec2::new(0.0, step.y)).distance(here);
        across.max(down)
    }

    fn cell_at(&self, xz: Vec2) -> f32 {
        let d = Vec3::new(xz.x, 0.0, xz.y) - self.eye;
        let depth = d.dot(self.forward);
        if depth <= 1e-4 {
            return 0.0;
        }
        let ndc = Vec2::new(d.dot(self.right), d.dot(self.up)) / (depth * self.tan_half);
        self.cell_at_ndc(ndc)
    }

    fn shape(&self) -> GridShape {
        GridShape { columns: self.columns, rows: self.rows }
    }

    fn mesh(&self) -> WaterMesh {
        let shape = self.shape();
        if self.rows == 0 {
            return WaterMesh { vertices: Vec::new(), shape };
        }
        let step = self.steps();
        let mut vertices = Vec::with_capacity(shape.vertex_count());
        for j in 0..=self.rows {
            for i in 0..=self.columns {
                let ndc = Vec2::new(self.x_range.x + i as f32 * step.x, self.y_range.x + j as f32 * step.y);
                vertices.push(MeshVertex { rest: self.rest(ndc).to_array(), cell: self.cell_at_ndc(ndc) });
            }
        }
        WaterMesh { vertices, shape }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn projected(camera: &Camera, size: (u32, u32)) -> Projector {
        match MeshView::new(&WaterSettings::default(), camera, size) {
            MeshView::Projected(p) => p,
            other => panic!("expected a projected grid, got {other:?}"),
        }
    }

    #[test]
    fn the_uniform_mirrors_the_wgsl_struct() {
        // Seven vec4s and four u32s: 16-byte aligned, as `struct Mesh` in water_mesh.wgsl.
        assert_eq!(std::mem::size_of::<MeshUniform>(), 128);
        let view = MeshView::new(&WaterSettings::default(), &Camera::default(), (320, 180));
        let u = view.uniform();
        assert_eq!((u.kind, u.columns, u.rows), (mesh_kind::PROJECTED, view.shape().columns, view.shape().rows));
        let fixed = WaterSettings { mesh: WaterMeshKind::Fixed, ..WaterSettings::default() };
        let u = MeshView::new(&fixed, &Camera::default(), (320, 180)).uniform();
        assert_eq!((u.kind, u.columns, u.rows), (mesh_kind::FIXED, 512, 512));
    }

    #[test]
    fn indices_of_fewer_rows_are_a_prefix() {
        let tall = GridShape { columns: 5, rows: 4 }.indices();
        let short = GridShape { columns: 5, rows: 2 }.indices();
        assert_eq!(tall.len(), 5 * 4 * 6);
        assert_eq!(&tall[..short.len()], &short[..]);
        assert_eq!(*tall.iter().max().unwrap() as usize, GridShape { columns: 5, rows: 4 }.vertex_count() - 1);
    }

    #[test]
    fn projected_vertices_lie_on_their_eye_rays() {
        let camera = Camera::default();
        let p = projected(&camera, (320, 180));
        let mesh = p.mesh();
        assert_eq!(mesh.vertices.len(), mesh.shape.vertex_count());
        assert!(mesh.shape.rows > 10 && mesh.shape.rows <= p.max_rows, "{:?}", mesh.shape);
        let view_proj = camera.projection(320.0 / 180.0) * camera.view();
        // The first vertex of the row above the margin projects back to its grid position.
        let step = p.steps();
        let j = ((-1.0 - p.y_range.x) / step.y).ceil() as u32;
        let i = ((-1.0 - p.x_range.x) / step.x).ceil() as u32;
        let v = mesh.vertices[(j * (p.columns + 1) + i) as usize];
        let clip = view_proj * Vec3::new(v.rest[0], 0.0, v.rest[1]).extend(1.0);
        let ndc = clip.truncate() / clip.w;
        let expected = Vec2::new(p.x_range.x + i as f32 * step.x, p.y_range.x + j as f32 * step.y);
        assert!((ndc.truncate() - expected).length() < 1e-3, "{ndc} vs {expected}");
    }

    #[test]
    fn cells_grow_with_distance_and_match_the_boat_lookup() {
        let p = projected(&Camera::default(), (320, 180));
        let near = p.cell_at(Vec2::new(5.0, 4.0));
        let far = p.cell_at(Vec2::new(-60.0, -50.0));
        // Measured 0.53 m and 457 m: a cell's depth side grows with the square of the distance
        // (about 190x from here to there), and the forward difference toward the horizon adds
        // more.
        assert!(near > 0.0 && far > 100.0 * near, "near {near} m, far {far} m");
        let mesh = p.mesh();
        let v = mesh.vertices[mesh.vertices.len() / 3];
        let looked_up = p.cell_at(Vec2::from(v.rest));
        assert!((looked_up - v.cell).abs() <= 1e-3 * v.cell.max(1.0), "{looked_up} vs {}", v.cell);
    }

    /// Mean screen area, in pixels, of the displaced triangles lying wholly on screen.
    fn mean_triangle_area(water: &WaterSettings, camera: &Camera, size: (u32, u32)) -> (f64, usize) {
        let mesh = MeshView::new(water, camera, size).mesh();
        let terms = waves::wave_terms(&water.waves);
        let view_proj = camera.projection(size.0 as f32 / size.1 as f32) * camera.view();
        let screen: Vec<Option<Vec2>> = mesh
            .vertices
            .iter()
            .map(|v| {
                let clip = view_proj * waves::displace_lod(&terms, Vec2::from(v.rest), 1.0, v.cell).extend(1.0);
                let ndc = clip.truncate() / clip.w;
                (clip.w > 0.0 && ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0)
                    .then(|| Vec2::new((ndc.x + 1.0) * 0.5 * size.0 as f32, (ndc.y + 1.0) * 0.5 * size.1 as f32))
            })
            .collect();
        let (mut sum, mut n) = (0.0f64, 0usize);
        for tri in mesh.shape.indices().chunks_exact(3) {
            if let [Some(a), Some(b), Some(c)] = [tri[0], tri[1], tri[2]].map(|i| screen[i as usize]) {
                sum += f64::from((b - a).perp_dot(c - a).abs() * 0.5);
                n += 1;
            }
        }
        (sum / n.max(1) as f64, n)
    }

    /// The bound: cells of 4 to 8 pixels a side, so triangles of 8 to 32 square
    /// pixels on average, at the default, grazing and top-down poses and at two sizes; the
    /// fixed grid, for contrast, packs sub-pixel triangles at the grazing pose.
    #[test]
    fn triangles_cover_a_few_pixels_each_at_every_pose() {
        let base = Camera::default();
        let poses = [
            ("default", base),
            ("grazing", Camera { eye: Vec3::new(13.0, 0.6, 7.0), target: Vec3::new(0.0, 0.9, 0.0), ..base }),
            ("top-down", Camera { eye: Vec3::new(4.5, 11.0, 3.5), target: Vec3::ZERO, ..base }),
        ];
        let water = WaterSettings::default();
        for size in [(320, 180), (1280, 720)] {
            for (name, camera) in poses {
                let (area, n) = mean_triangle_area(&water, &camera, size);
                eprintln!("{name} {size:?}: mean triangle {area:.2} px^2 over {n}");
                assert!(n > 500, "{name} {size:?}: {n} triangles on screen");
                assert!((8.0..=32.0).contains(&area), "{name} {size:?}: mean triangle {area:.2} px^2 over {n}");
            }
        }
        let fixed = WaterSettings { mesh: WaterMeshKind::Fixed, ..water };
        let (area, _) = mean_triangle_area(&fixed, &poses[1].1, (1280, 720));
        assert!(area < 4.0, "fixed grid at the grazing pose: mean triangle {area:.2} px^2");
    }

    #[test]
    fn views_without_water_have_no_rows_and_low_eyes_fall_back() {
        let up = Camera { eye: Vec3::new(0.0, 3.0, 0.0), target: Vec3::new(0.0, 50.0, 1.0), ..Camera::default() };
        assert_eq!(projected(&up, (320, 180)).mesh().vertices.len(), 0);
        let low = Camera { eye: Vec3::new(0.0, 0.01, 0.0), ..Camera::default() };
        assert!(matches!(MeshView::new(&WaterSettings::default(), &low, (320, 180)), MeshView::Fixed { .. }));
        let down = Camera { eye: Vec3::new(0.0, 11.0, 0.0), target: Vec3::ZERO, ..Camera::default() };
        let p = projected(&down, (320, 180));
        assert!(p.rows > 0 && p.y_range.y > 1.0, "straight down covers the whole screen: {:?}", p.y_range);
    }
}
