//! The ray tracer: one primary ray through each pixel centre (where the GPU rasterises), the
//! water's reflected ray traced against the boat, and the GPU's shading formulas.

use glam::{Mat4, Vec2, Vec3};
use rayon::prelude::*;
use water_ssr::scene::shade_boat;
use water_ssr::settings::{BACKFACE_TOLERANCE, DEPTH_SLACK};
use water_ssr::waves::{self, WaveTerm};
use water_ssr::{sky, Camera, Scene, SettingsError};

use crate::color::srgb8;
use crate::triangles::{TrianglesError, WorldMesh};
use crate::water::{WaterHit, WaterSurface};

/// Rendering the reference failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// Width or height is zero.
    #[error("reference size {width}x{height} is empty: width and height must both be at least 1")]
    Size {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// The scene or the camera is invalid.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// A mesh could not be built.
    #[error(transparent)]
    Mesh(#[from] TrianglesError),
}

/// What a primary ray sees first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PixelKind {
    /// Nothing: the sky.
    #[default]
    Sky,
    /// The boat (including its insides seen through the water-clip cap).
    Boat,
    /// Visible water.
    Water,
}

/// Where the true hit point of a reflected ray lies for the camera: whether screen-space
/// tracing could find it at all (`docs/method.md`, "Misses explained").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HitVisibility {
    /// Seen by the camera: it is in the depth buffer, so a tracer could find it.
    OnScreen,
    /// Outside the image or behind the eye.
    OffScreen,
    /// In the image but behind nearer geometry, or seen from the other side of the surface:
    /// the depth buffer and the colour target hold something else there.
    Hidden,
    /// In the image and facing the camera, but between pixel centres: the centre of its pixel
    /// sees past it (the sky, the water, or boat surface well behind it), so the boat-only
    /// depth buffer holds no sample of it. A silhouette edge narrower than the pixel grid.
    Unsampled,
}

/// Everything the reference knows about one pixel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pixel {
    /// What the primary ray sees.
    pub kind: PixelKind,
    /// Final colour, linear RGB, before clamping.
    pub color: Vec3,
    /// Water only: the reflected colour, linear RGB: the boat where the reflected ray hits
    /// it, the sky along the reflected ray otherwise (the quantity the GPU composites as
    /// `ssr.rgb + (1 - ssr.a) * sky(r)`). Zero elsewhere.
    pub reflected: Vec3,
    /// Water only: the sky along the reflected ray. Zero elsewhere.
    pub sky: Vec3,
    /// Water only: distance in metres from the water point to the boat along the reflected
    /// ray; `None` when it reaches the sky.
    pub hit_distance: Option<f32>,
    /// Water only: the water point and its shading normal.
    pub surface: Option<(Vec3, Vec3)>,
    /// Water with a true hit only: whether the camera sees the hit point.
    pub hit_visibility: Option<HitVisibility>,
}

impl Pixel {
    /// Whether this is a visible water pixel.
    pub fn is_water(&self) -> bool {
        self.kind == PixelKind::Water
    }

    /// Whether this water pixel reflects the boat.
    pub fn reflection_hit(&self) -> bool {
        self.hit_distance.is_some()
    }
}

/// The reference image with its per-pixel buffers.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row after row, top row first (as the GPU images).
    pub pixels: Vec<Pixel>,
    /// Water triangles traced (0 for flat water, traced as the exact plane).
    pub water_triangles: usize,
}

impl ReferenceImage {
    /// The pixel at (`x`, `y`), `y` down.
    pub fn pixel(&self, x: u32, y: u32) -> &Pixel {
        &self.pixels[(y * self.width + x) as usize]
    }

    /// The final image as sRGB RGBA8, clamped as an `Rgba8UnormSrgb` target stores it.
    pub fn srgb_rgba8(&self) -> Vec<u8> {
        self.pixels.iter().flat_map(|p| [srgb8(p.color.x), srgb8(p.color.y), srgb8(p.color.z), 255]).collect()
    }

    /// Visible-water mask.
    pub fn water_mask(&self) -> Vec<bool> {
        self.pixels.iter().map(Pixel::is_water).collect()
    }

    /// Reflection-hit mask (water pixels whose reflected ray hits the boat).
    pub fn hit_mask(&self) -> Vec<bool> {
        self.pixels.iter().map(Pixel::reflection_hit).collect()
    }
}

/// Per-frame constants of the tracer.
struct Tracer<'a> {
    scene: &'a Scene,
    camera: &'a Camera,
    inv_view: Mat4,
    forward: Vec3,
    tan_half: f32,
    aspect: f32,
    size: (u32, u32),
    time: f32,
    terms: Vec<WaveTerm>,
    boat: Option<WorldMesh>,
    cap: Option<WorldMesh>,
    water: WaterSurface,
    view_proj: Mat4,
}

/// Ray traces `scene` at time `t` as `camera` sees it, at `size` pixels.
pub fn render(scene: &Scene, camera: &Camera, t: f32, size: (u32, u32)) -> Result<ReferenceImage, RenderError> {
    let (width, height) = size;
    if width == 0 || height == 0 {
        return Err(RenderError::Size { width, height });
    }
    scene.validate()?;
    camera.validate()?;
    let tracer = Tracer::new(scene, camera, t, size)?;
    let mut pixels = vec![Pixel::default(); (width * height) as usize];
    pixels.par_chunks_mut(width as usize).enumerate().for_each(|(y, row)| {
        for (x, px) in row.iter_mut().enumerate() {
            *px = tracer.pixel(x as u32, y as u32);
        }
    });
    Ok(ReferenceImage { width, height, pixels, water_triangles: tracer.water.triangle_count() })
}

impl<'a> Tracer<'a> {
    fn new(scene: &'a Scene, camera: &'a Camera, time: f32, size: (u32, u32)) -> Result<Self, RenderError> {
        let aspect = size.0 as f32 / size.1 as f32;
        let inv_view = camera.view().inverse();
        let view_proj = camera.projection(aspect) * camera.view();
        let mesh = water_ssr::scene::MeshView::new(&scene.water, camera, size);
        let model = scene.boat_transform_on(time, &|xz| mesh.cell_at(xz));
        Ok(Self {
            scene,
            camera,
            inv_view,
            forward: inv_view.transform_vector3(-Vec3::Z).normalize(),
            tan_half: (camera.fov_y_deg.to_radians() * 0.5).tan(),
            aspect,
            size,
            time,
            terms: waves::wave_terms(&scene.water.waves),
            boat: WorldMesh::new("boat", &scene.boat, model)?,
            cap: WorldMesh::new("water_clip", &scene.water_clip, model)?,
            water: WaterSurface::new(&scene.water, camera, size, time)?,
            view_proj,
        })
    }

    /// Whether the camera sees the side of the boat surface at `point` (normal `normal`)
    /// that the reflected ray `ray` meets, as the depth buffer holds it: `point` projects into
    /// the image, in front of the eye; the boat surface that pixel's centre sees lies at
    /// `point`'s depth (nearer: the depth buffer holds something in front of it, nearer
    /// geometry or a surface too steep to own a pixel; farther, or no boat at all: the pixel
    /// centre passes beside a silhouette that the raster does not sample); and it is seen from
    /// the side the ray meets (the hull is one sheet drawn from both sides: seen from its
    /// other side, the image holds the wrong face).
    fn visibility(&self, point: Vec3, normal: Vec3, ray: Vec3) -> HitVisibility {
        let clip = self.view_proj * point.extend(1.0);
        let ndc = clip.truncate() / clip.w;
        if clip.w <= self.camera.near || ndc.x.abs() >= 1.0 || ndc.y.abs() >= 1.0 {
            return HitVisibility::OffScreen;
        }
        if normal.dot(self.camera.eye - point) * normal.dot(-ray) < 0.0 {
            return HitVisibility::Hidden;
        }
        let (w, h) = (self.size.0 as f32, self.size.1 as f32);
        let x = ((ndc.x * 0.5 + 0.5) * w).floor().clamp(0.0, w - 1.0) as u32;
        let y = ((0.5 - ndc.y * 0.5) * h).floor().clamp(0.0, h - 1.0) as u32;
        let dir = self.ray_dir(x, y);
        let depth = |p: Vec3| (p - self.camera.eye).dot(self.forward);
        let target = depth(point);
        // Nearer than the hit point by more than a depth buffer's precision at that distance.
        let slack = DEPTH_SLACK.0 + DEPTH_SLACK.1 * target;
        let seen = self.boat.as_ref().and_then(|b| b.cast(self.camera.eye, dir, f32::MAX));
        let Some(seen) = seen else { return HitVisibility::Unsampled };
        let gap = depth(seen.position) - target;
        // The normal target holds the pixel's surface turned toward the eye; a tracer that
        // refuses back faces (`trace.wgsl`) refuses a ray that meets it from behind, as at a
        // sharp edge whose other face owns the pixel.
        let towards_eye = if seen.normal.dot(self.camera.eye - seen.position) < 0.0 { -seen.normal } else { seen.normal };
        if gap < -slack {
            HitVisibility::Hidden
        } else if gap > slack || towards_eye.normalize().dot(ray) > BACKFACE_TOLERANCE {
            HitVisibility::Unsampled
        } else {
            HitVisibility::OnScreen
        }
    }

    /// Unit world direction through the centre of pixel (`x`, `y`).
    fn ray_dir(&self, x: u32, y: u32) -> Vec3 {
        let ndc = Vec2::new(2.0 * (x as f32 + 0.5) / self.size.0 as f32 - 1.0, 1.0 - 2.0 * (y as f32 + 0.5) / self.size.1 as f32);
        let view = Vec3::new(ndc.x * self.tan_half * self.aspect, ndc.y * self.tan_half, -1.0);
        self.inv_view.transform_vector3(view).normalize()
    }

    fn pixel(&self, x: u32, y: u32) -> Pixel {
        let dir = self.ray_dir(x, y);
        // The GPU clips at the near and far planes (view depth), so the ray starts at the near
        // plane and ends at the far plane.
        let cos = dir.dot(self.forward);
        let (t0, t1) = (self.camera.near / cos, self.camera.far / cos);
        let start = self.camera.eye + dir * t0;
        let span = t1 - t0;
        let boat = self.boat.as_ref().and_then(|b| b.cast(start, dir, span));
        let water = self.water.cast(start, dir, span).filter(|w| !self.clipped(start, dir, w.t));
        match (boat, water) {
            (Some(b), w) if w.is_none_or(|w| b.t < w.t) => Pixel {
                kind: PixelKind::Boat,
                color: shade_boat(b.albedo, b.normal, b.position, self.camera.eye, self.scene),
                ..Pixel::default()
            },
            (_, Some(w)) => self.water_pixel(&w),
            _ => Pixel { color: sky::radiance(dir, &self.scene.sky, &self.scene.sun), ..Pixel::default() },
        }
    }

    /// Whether the water-clip cap lies in front of the water at `t` (the GPU discards such
    /// water: it is inside the hull).
    fn clipped(&self, start: Vec3, dir: Vec3, t: f32) -> bool {
        self.cap.as_ref().is_some_and(|cap| cap.cast(start, dir, t).is_some())
    }

    /// `water_shade.wgsl`'s shading, with the reflected ray traced instead of marched.
    fn water_pixel(&self, hit: &WaterHit) -> Pixel {
        let (scene, water) = (self.scene, &self.scene.water);
        let p = hit.position;
        let n = waves::normal(&self.terms, hit.rest, self.time);
        let v = (self.camera.eye - p).normalize();
        let l = scene.sun.direction();
        let h = (l + v).normalize();
        let sun = Vec3::from(scene.sun.color) * scene.sun.intensity;
        let n_dot_l = n.dot(l);
        let body = Vec3::from(water.color);
        let diffuse = body * (sky::ambient(&scene.sky) + sun * water.diffuse * n_dot_l.max(0.0));
        let specular = if n_dot_l > 0.0 {
            water.specular * Vec3::from(water.specular_color) * sun * n.dot(h).max(0.0).powf(water.shininess)
        } else {
            Vec3::ZERO
        };
        let r = reflect(-v, n);
        let sky = sky::radiance(r, &scene.sky, &scene.sun);
        let boat = self.boat.as_ref().and_then(|b| b.cast(p, r, f32::MAX));
        let reflected = boat.map_or(sky, |b| shade_boat(b.albedo, b.normal, b.position, p, scene));
        // water_shade.wgsl's weight: Schlick's Fresnel term, or the constant reflectivity.
        let weight = if water.fresnel {
            let f0 = water.fresnel_f0;
            f0 + (1.0 - f0) * (1.0 - n.dot(v).clamp(0.0, 1.0)).powi(5)
        } else {
            water.reflectivity
        };
        Pixel {
            kind: PixelKind::Water,
            color: diffuse + specular + weight * reflected,
            reflected,
            sky,
            hit_distance: boat.map(|b| b.t),
            surface: Some((p, n)),
            hit_visibility: boat.map(|b| self.visibility(b.position, b.normal, r)),
        }
    }
}

/// WGSL's `reflect(i, n)`: `i - 2 dot(n, i) n`.
fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - 2.0 * n.dot(i) * n
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A boat point in pixel (`x`, `y`) seen along the camera's ray through `offset` (in
    /// pixels from the pixel's corner), with its normal and that ray.
    fn boat_point(tracer: &Tracer<'_>, x: u32, y: u32, offset: Vec2) -> Option<(Vec3, Vec3, Vec3)> {
        let (w, h) = (tracer.size.0 as f32, tracer.size.1 as f32);
        let ndc = Vec2::new(2.0 * (x as f32 + offset.x) / w - 1.0, 1.0 - 2.0 * (y as f32 + offset.y) / h);
        let view = Vec3::new(ndc.x * tracer.tan_half * tracer.aspect, ndc.y * tracer.tan_half, -1.0);
        let dir = tracer.inv_view.transform_vector3(view).normalize();
        let hit = tracer.boat.as_ref()?.cast(tracer.camera.eye, dir, f32::MAX)?;
        Some((hit.position, hit.normal, dir))
    }

    /// The camera's own view of the boat: the surface a pixel centre sees is on screen; a
    /// surface point beside a silhouette, inside a pixel whose centre sees past the boat, is
    /// unsampled (the depth buffer holds no sample of it); a point seen from its back is
    /// hidden.
    #[test]
    fn silhouette_points_between_pixel_centres_are_unsampled() {
        let (scene, camera) = (Scene::default(), Camera::default());
        let tracer = Tracer::new(&scene, &camera, 0.0, (160, 90)).unwrap();
        let centre = Vec2::splat(0.5);
        let (mut on_screen, mut unsampled) = (0, 0);
        for y in 0..90 {
            for x in 0..159 {
                let (Some(inside), None) = (boat_point(&tracer, x, y, centre), boat_point(&tracer, x + 1, y, centre)) else {
                    continue;
                };
                // The camera's own ray meets the side it sees; its reverse meets the other side.
                let (p, n, ray) = inside;
                assert_eq!(tracer.visibility(p, n, ray), HitVisibility::OnScreen, "pixel ({x}, {y}) centre");
                assert_eq!(tracer.visibility(p, n, -ray), HitVisibility::Hidden, "pixel ({x}, {y}) seen from behind");
                on_screen += 1;
                // The right neighbour's centre misses the boat; its left edge may still touch it.
                if let Some((q, m, ray)) = boat_point(&tracer, x + 1, y, Vec2::new(0.02, 0.5)) {
                    assert_eq!(tracer.visibility(q, m, ray), HitVisibility::Unsampled, "pixel ({}, {y}) edge", x + 1);
                    unsampled += 1;
                }
            }
        }
        assert!(on_screen > 20 && unsampled > 5, "{on_screen} silhouette pixels, {unsampled} with boat at their edge");
    }
}
