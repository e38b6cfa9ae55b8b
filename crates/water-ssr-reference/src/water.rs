//! The water surface exactly as the GPU rasterises it.
//!
//! The GPU draws the mesh of [`MeshView`] for the camera and target size (a projected grid,
//! or the fixed grid), each rest vertex displaced by [`waves::displace_lod`] with its cell
//! size at time `t`, as flat triangles; the fragment shader evaluates [`waves::normal`] at
//! the perspective-correctly interpolated rest position. Here the same
//! displaced triangles are ray traced, and the rest position is interpolated with the hit's
//! barycentric weights (perspective-correct interpolation on the GPU is exactly the 3D
//! barycentric interpolation), so both evaluate the normal at the same rest position.
//! Only triangles that touch the view frustum are kept; the others cannot be seen by a
//! primary ray. Flat water on the fixed grid is the plane y = 0 over the grid's square,
//! exactly; on a projected grid, its flat triangles.

use glam::{Vec2, Vec3, Vec4};
use water_ssr::scene::MeshView;
use water_ssr::waves::{self, WaveTerm};
use water_ssr::{Camera, WaterSettings};

use crate::triangles::{Triangles, TrianglesError};

/// A primary ray's intersection with the water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaterHit {
    /// Distance along the ray.
    pub t: f32,
    /// World position of the hit.
    pub position: Vec3,
    /// The undisplaced grid position (XZ) the GPU would interpolate at this point.
    pub rest: Vec2,
}

/// The water at one instant, ready for ray casts.
pub enum WaterSurface {
    /// All waves flat on the fixed grid: the plane y = 0 inside `|x|, |z| <= extent`.
    Flat {
        /// Half the side of the grid.
        extent: f32,
    },
    /// The displaced mesh triangles that touch the view frustum.
    Displaced {
        /// Triangles and BVH; `None` when no triangle is in view.
        triangles: Option<Box<Triangles>>,
        /// Rest position of every grid vertex.
        rest: Vec<Vec2>,
    },
}

impl WaterSurface {
    /// The surface of `water` at time `t` as the GPU meshes it for `camera` on a `size`
    /// target, keeping what the camera can see.
    pub fn new(water: &WaterSettings, camera: &Camera, size: (u32, u32), t: f32) -> Result<Self, TrianglesError> {
        let view = MeshView::new(water, camera, size);
        if let (MeshView::Fixed { extent, .. }, true) = (view, water.is_flat()) {
            return Ok(Self::Flat { extent });
        }
        let view_proj = camera.projection(size.0 as f32 / size.1 as f32) * camera.view();
        let mesh = view.mesh();
        let terms: Vec<WaveTerm> = waves::wave_terms(&water.waves);
        let positions: Vec<Vec3> = mesh.vertices.iter().map(|v| waves::displace_lod(&terms, Vec2::from(v.rest), t, v.cell)).collect();
        let outcodes: Vec<u8> = positions.iter().map(|&p| outcode(view_proj * p.extend(1.0))).collect();
        let indices = mesh.shape.indices();
        let visible: Vec<u32> = indices
            .chunks_exact(3)
            .filter(|tri| tri.iter().fold(0x3f, |acc, &i| acc & outcodes[i as usize]) == 0)
            .flatten()
            .copied()
            .collect();
        let triangles = Triangles::new("water", positions, &visible)?.map(Box::new);
        Ok(Self::Displaced { triangles, rest: mesh.vertices.iter().map(|v| Vec2::from(v.rest)).collect() })
    }

    /// Number of triangles traced (0 for the exact plane).
    pub fn triangle_count(&self) -> usize {
        match self {
            Self::Flat { .. } => 0,
            Self::Displaced { triangles, .. } => triangles.as_ref().map_or(0, |t| t.len()),
        }
    }

    /// The closest hit with `0 <= t < max_t` along `origin + t * dir`.
    pub fn cast(&self, origin: Vec3, dir: Vec3, max_t: f32) -> Option<WaterHit> {
        match self {
            Self::Flat { extent } => {
                let t = -origin.y / dir.y;
                let p = origin + dir * t;
                let inside = p.x.abs() <= *extent && p.z.abs() <= *extent;
                (t.is_finite() && t >= 0.0 && t < max_t && inside).then(|| WaterHit { t, position: p, rest: Vec2::new(p.x, p.z) })
            }
            Self::Displaced { triangles, rest } => {
                let hit = triangles.as_ref()?.cast(origin, dir, max_t)?;
                let [a, b, c] = triangles.as_ref()?.triangle(hit.triangle).map(|i| rest[i as usize]);
                let w = hit.barycentric;
                Some(WaterHit { t: hit.t, position: origin + dir * hit.t, rest: a * w.x + b * w.y + c * w.z })
            }
        }
    }
}

/// Bits for the clip-space half-spaces a point lies outside of: left, right, bottom, top,
/// near (WebGPU z < 0), far. A triangle whose three vertices share a bit is invisible.
fn outcode(c: Vec4) -> u8 {
    u8::from(c.x < -c.w)
        | u8::from(c.x > c.w) << 1
        | u8::from(c.y < -c.w) << 2
        | u8::from(c.y > c.w) << 3
        | u8::from(c.z < 0.0) << 4
        | u8::from(c.z > c.w) << 5
}

#[cfg(test)]
mod tests {
    use super::*;
    use water_ssr::Camera;

    #[test]
    fn displaced_hits_lie_on_the_wave_surface() {
        let fixed = WaterSettings { mesh: water_ssr::WaterMeshKind::Fixed, ..WaterSettings::default() };
        let camera = Camera::default();
        let surface = WaterSurface::new(&fixed, &camera, (320, 180), 1.0).unwrap();
        let full = (fixed.grid_resolution * fixed.grid_resolution * 2) as usize;
        assert!(surface.triangle_count() > 0 && surface.triangle_count() < full, "culling kept {}", surface.triangle_count());
        // The projected grid, margins and all, culled to what the camera sees: measured 2183 of
        // its triangles: the screen holds 54 x 31 six-pixel cells (3348 triangles), the water
        // below the horizon about two-thirds of it.
        let projected = WaterSurface::new(&WaterSettings::default(), &camera, (320, 180), 1.0).unwrap();
        let kept = projected.triangle_count();
        let drawn = MeshView::new(&WaterSettings::default(), &camera, (320, 180)).shape().index_count() / 3;
        assert!(kept < drawn && (1850..=2500).contains(&kept), "projected: {kept} of {drawn} triangles kept");
        let terms = waves::wave_terms(&fixed.waves);
        let dir = (camera.target - camera.eye).normalize();
        let down = (dir - Vec3::Y * 0.3).normalize();
        let hit = surface.cast(camera.eye, down, f32::MAX).expect("a ray aimed down hits the water");
        // The interpolated rest position displaces to (nearly) the hit: the grid is fine here.
        let on_surface = waves::displace(&terms, hit.rest, 1.0);
        assert!(on_surface.distance(hit.position) < 0.01, "{on_surface} vs {}", hit.position);
    }

    #[test]
    fn flat_water_is_the_bounded_plane() {
        let s = WaterSurface::Flat { extent: 10.0 };
        let hit = s.cast(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.6, -0.8, 0.0), f32::MAX).unwrap();
        assert!((hit.t - 2.5).abs() < 1e-6 && hit.position.y.abs() < 1e-6);
        assert!(s.cast(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.6, 0.8, 0.0), f32::MAX).is_none());
        assert!(s.cast(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.999, -0.0447, 0.0).normalize(), f32::MAX).is_none(), "past the extent");
    }
}
