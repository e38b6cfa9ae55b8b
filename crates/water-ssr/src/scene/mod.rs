//! The scene the renderer draws: a boat (any triangle mesh), its water-clip cap, the water,
//! the sun and the sky. [`Scene::default`] is the embedded boat scene, needing no files.

pub mod boat;
pub mod mesh;
pub mod texture;
pub mod water_grid;
pub mod water_mesh;

use glam::{Mat4, Quat, Vec2, Vec3};

use crate::error::SettingsError;
use crate::settings::{SkySettings, SunSettings, WaterSettings};
use crate::waves;
pub use mesh::{Mesh, MeshDraw, MeshPart, Vertex};
pub use texture::{BoatTexture, TextureImage, Wrap};
pub use water_grid::{water_grid, WaterGrid};
pub use water_mesh::{GridShape, MeshVertex, MeshView, WaterMesh};

/// Blinn-Phong constants shared by every boat surface (albedo comes per vertex, times the
/// part's base-colour texture).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoatMaterial {
    /// Specular coefficient k_S, in [0, 10].
    pub specular: f32,
    /// Blinn-Phong exponent m, in [1, 10000].
    pub shininess: f32,
}

impl Default for BoatMaterial {
    fn default() -> Self {
        Self { specular: 0.25, shininess: 48.0 }
    }
}

/// Everything that is drawn, except the camera and the SSR settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The floating object, in object space with its waterline at y = 0.
    pub boat: Mesh,
    /// Closes the boat's open top for the water: water behind it (inside the hull) is not
    /// drawn. Empty for a closed model. Same object space as `boat`.
    pub water_clip: Mesh,
    /// Boat material.
    pub material: BoatMaterial,
    /// Water waves and material.
    pub water: WaterSettings,
    /// The sun.
    pub sun: SunSettings,
    /// The sky.
    pub sky: SkySettings,
    /// Points (object space, y = 0) where the boat samples the waves to float; empty = fixed.
    pub float_points: Vec<Vec3>,
}

impl Default for Scene {
    fn default() -> Self {
        let (boat, water_clip) = boat::default_boat();
        Self {
            boat,
            water_clip,
            material: BoatMaterial::default(),
            water: WaterSettings::default(),
            sun: SunSettings::default(),
            sky: SkySettings::default(),
            float_points: boat::float_points().to_vec(),
        }
    }
}

impl Scene {
    /// Validates every settings block and the material.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.water.validate()?;
        self.sun.validate()?;
        self.sky.validate()?;
        let m = self.material;
        if !(m.specular.is_finite() && (0.0..=10.0).contains(&m.specular)) {
            return Err(SettingsError::new("boat.specular", m.specular, "must be a finite number in [0, 10]".into()));
        }
        if !(m.shininess.is_finite() && (1.0..=10_000.0).contains(&m.shininess)) {
            return Err(SettingsError::new("boat.shininess", m.shininess, "must be a finite number in [1, 10000]".into()));
        }
        Ok(())
    }

    /// Object-to-world matrix of the floating boat at time `t`: heave is the mean wave
    /// height under the float points, pitch and roll follow the bow-stern and port-starboard
    /// height differences. Heights are sampled at the rest position of each point, which
    /// ignores the waves' small horizontal displacement. Every wave counts, as on the fixed
    /// grid; [`Self::boat_transform_on`] floats the boat on the mesh of one view.
    pub fn boat_transform(&self, t: f32) -> Mat4 {
        self.boat_transform_on(t, &|_| 0.0)
    }

    /// [`Self::boat_transform`] on a mesh whose cell at rest position `xz` is `cell(xz)`
    /// metres wide ([`MeshView::cell_at`]): the boat follows the waves that mesh draws, not
    /// the ones it fades out.
    pub fn boat_transform_on(&self, t: f32, cell: &dyn Fn(Vec2) -> f32) -> Mat4 {
        let pts = &self.float_points;
        if pts.is_empty() || self.water.is_flat() {
            return Mat4::IDENTITY;
        }
        let terms = waves::wave_terms(&self.water.waves);
        let h: Vec<f32> = pts
            .iter()
            .map(|p| {
                let xz = Vec2::new(p.x, p.z);
                waves::displace_lod(&terms, xz, t, cell(xz)).y
            })
            .collect();
        let heave = h.iter().sum::<f32>() / h.len() as f32;
        // Least-squares plane y = heave + a x + b z through the samples.
        let (mut sxx, mut szz, mut sxy, mut szy) = (0.0, 0.0, 0.0, 0.0);
        for (p, &y) in pts.iter().zip(&h) {
            sxx += p.x * p.x;
            szz += p.z * p.z;
            sxy += p.x * (y - heave);
            szy += p.z * (y - heave);
        }
        let slope_x = if sxx > 1e-6 { sxy / sxx } else { 0.0 };
        let slope_z = if szz > 1e-6 { szy / szz } else { 0.0 };
        let rotation = Quat::from_rotation_z(slope_x.atan()) * Quat::from_rotation_x(-slope_z.atan());
        Mat4::from_rotation_translation(rotation, Vec3::Y * heave)
    }
}

/// Blinn-Phong shading of an opaque surface, as `boat.wgsl` computes it: two-sided normal,
/// ambient + Lambert + `k_S (n·h)^m` highlight, in linear RGB.
pub fn shade_boat(albedo: Vec3, normal: Vec3, position: Vec3, eye: Vec3, scene: &Scene) -> Vec3 {
    let v = (eye - position).normalize();
    let mut n = normal.normalize();
    if n.dot(v) < 0.0 {
        n = -n;
    }
    let l = scene.sun.direction();
    let h = (l + v).normalize();
    let light = Vec3::from(scene.sun.color) * scene.sun.intensity;
    let diffuse = albedo * (crate::sky::ambient(&scene.sky) + light * n.dot(l).max(0.0));
    let specular = light * scene.material.specular * n.dot(h).max(0.0).powf(scene.material.shininess);
    diffuse + if n.dot(l) > 0.0 { specular } else { Vec3::ZERO }
}
