//! The procedural sky: one CPU function, baked into the cube map the GPU samples and called
//! directly by the reference tracer, so both see the same sky.

use glam::Vec3;

use crate::settings::{SkySettings, SunSettings};

/// Linear RGB radiance of the sky seen along the unit direction `dir`.
pub fn radiance(dir: Vec3, sky: &SkySettings, sun: &SunSettings) -> Vec3 {
    let (zenith, horizon, ground) = (Vec3::from(sky.zenith), Vec3::from(sky.horizon), Vec3::from(sky.ground));
    let y = dir.y.clamp(-1.0, 1.0);
    let base = if y >= 0.0 { horizon.lerp(zenith, y.powf(0.45)) } else { horizon.lerp(ground, (-y).powf(0.35)) };
    let sun_color = Vec3::from(sun.color) * sun.intensity;
    let cos_angle = dir.dot(sun.direction()).clamp(-1.0, 1.0);
    let glow = sun_color * (0.18 * cos_angle.max(0.0).powi(48) + 0.06 * cos_angle.max(0.0).powi(6));
    let radius = sky.sun_size_deg.to_radians();
    let disc = smoothstep((radius * 1.25).cos(), radius.cos(), cos_angle);
    base + glow + sun_color * (sky.sun_brightness * disc)
}

/// Ambient light colour on the boat and the water: a fraction of the horizon colour.
pub fn ambient(sky: &SkySettings) -> Vec3 {
    Vec3::from(sky.horizon) * sky.ambient
}

/// Unit direction through the centre of texel (`x`, `y`) of cube face `face` (WebGPU order
/// +X, -X, +Y, -Y, +Z, -Z) of size `n`.
pub fn cube_texel_direction(face: usize, x: u32, y: u32, n: u32) -> Vec3 {
    let u = 2.0 * (x as f32 + 0.5) / n as f32 - 1.0;
    let v = 2.0 * (y as f32 + 0.5) / n as f32 - 1.0;
    let d = match face {
        0 => Vec3::new(1.0, -v, -u),
        1 => Vec3::new(-1.0, -v, u),
        2 => Vec3::new(u, 1.0, v),
        3 => Vec3::new(u, -1.0, -v),
        4 => Vec3::new(u, -v, 1.0),
        _ => Vec3::new(-u, -v, -1.0),
    };
    d.normalize()
}

/// The six faces as RGBA half floats, face after face, row after row.
pub fn bake_cube(sky: &SkySettings, sun: &SunSettings) -> Vec<half::f16> {
    let n = sky.resolution;
    let mut out = Vec::with_capacity(6 * (n * n * 4) as usize);
    for face in 0..6 {
        for y in 0..n {
            for x in 0..n {
                let c = radiance(cube_texel_direction(face, x, y, n), sky, sun);
                out.extend([c.x, c.y, c.z, 1.0].map(|v| half::f16::from_f32(v.min(60000.0))));
            }
        }
    }
    out
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_faces_point_along_their_axes() {
        let axes = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        for (face, axis) in axes.iter().enumerate() {
            assert!(cube_texel_direction(face, 8, 8, 16).dot(*axis) > 0.99);
        }
    }

    #[test]
    fn sun_disc_is_brightest() {
        let (sky, sun) = (SkySettings::default(), SunSettings::default());
        let at_sun = radiance(sun.direction(), &sky, &sun);
        let away = radiance(-sun.direction(), &sky, &sun);
        assert!(at_sun.x > 5.0 * away.x);
    }
}
