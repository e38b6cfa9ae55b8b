//! Gerstner waves on the CPU, bit-for-bit the formula of `shaders/gerstner.wgsl`.
//!
//! The GPU displaces the water grid with this sum and computes per-pixel normals from its
//! analytic derivatives; the CPU copy places the floating boat and lets the reference tracer
//! build the identical surface.

use glam::{Vec2, Vec3};

use crate::settings::Wave;

/// A wave with its derived constants, as the shader receives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveTerm {
    /// Unit travel direction in the XZ plane.
    pub dir: Vec2,
    /// Amplitude A in metres.
    pub amplitude: f32,
    /// Wave number k = 2π / λ.
    pub k: f32,
    /// Angular frequency ω = k · speed.
    pub omega: f32,
    /// Horizontal displacement factor Q, normalised so that Σ Q k A ≤ 1 (no loops).
    pub q: f32,
}

/// Derives the per-wave constants; flat waves are dropped.
pub fn wave_terms(waves: &[Wave]) -> Vec<WaveTerm> {
    let live: Vec<&Wave> = waves.iter().filter(|w| w.amplitude > 0.0).collect();
    let n = live.len() as f32;
    live.into_iter()
        .map(|w| {
            let k = std::f32::consts::TAU / w.wavelength;
            let a = w.direction_deg.to_radians();
            WaveTerm {
                dir: Vec2::new(a.cos(), -a.sin()),
                amplitude: w.amplitude,
                k,
                omega: k * w.speed,
                q: w.steepness / (k * w.amplitude * n),
            }
        })
        .collect()
}

/// How much of a wave of wave number `k` a mesh with cells `cell` metres wide keeps in its
/// displacement: all of it when the wavelength spans four cells or more, none at two or
/// fewer, smoothly between (`gerstner.wgsl`'s `wave_fade`). `cell = 0` keeps every wave.
pub fn fade(k: f32, cell: f32) -> f32 {
    let wavelength = std::f32::consts::TAU / k;
    let x = ((wavelength - 2.0 * cell) / (2.0 * cell + 1e-6)).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// The displaced surface point for the rest position `xz` at time `t` seconds.
pub fn displace(terms: &[WaveTerm], xz: Vec2, t: f32) -> Vec3 {
    displace_lod(terms, xz, t, 0.0)
}

/// [`displace`] on a mesh whose cell at `xz` is `cell` metres wide: waves too short for the
/// cell are faded out ([`fade`]), as the GPU's vertex shader does.
pub fn displace_lod(terms: &[WaveTerm], xz: Vec2, t: f32, cell: f32) -> Vec3 {
    let mut p = Vec3::new(xz.x, 0.0, xz.y);
    for w in terms {
        let theta = w.k * w.dir.dot(xz) - w.omega * t;
        let (s, c) = theta.sin_cos();
        let a = w.amplitude * fade(w.k, cell);
        p.x += w.q * a * w.dir.x * c;
        p.y += a * s;
        p.z += w.q * a * w.dir.y * c;
    }
    p
}

/// The exact unit normal of the displaced surface at rest position `xz`: the cross product
/// of the analytic partial derivatives of [`displace`].
pub fn normal(terms: &[WaveTerm], xz: Vec2, t: f32) -> Vec3 {
    let mut dx = Vec3::X;
    let mut dz = Vec3::Z;
    for w in terms {
        let theta = w.k * w.dir.dot(xz) - w.omega * t;
        let (s, c) = theta.sin_cos();
        let wa = w.k * w.amplitude;
        let qs = w.q * wa * s;
        dx += Vec3::new(-qs * w.dir.x * w.dir.x, wa * w.dir.x * c, -qs * w.dir.x * w.dir.y);
        dz += Vec3::new(-qs * w.dir.x * w.dir.y, wa * w.dir.y * c, -qs * w.dir.y * w.dir.y);
    }
    dz.cross(dx).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_waves_give_the_plane() {
        let terms = wave_terms(&[Wave::deep_water(0.0, 5.0, 10.0, 0.5)]);
        assert!(terms.is_empty());
        assert_eq!(displace(&terms, Vec2::new(3.0, -2.0), 1.0), Vec3::new(3.0, 0.0, -2.0));
        assert_eq!(normal(&terms, Vec2::new(3.0, -2.0), 1.0), Vec3::Y);
    }

    #[test]
    fn fade_keeps_long_waves_and_drops_short_ones() {
        let k = |wavelength: f32| std::f32::consts::TAU / wavelength;
        assert_eq!(fade(k(1.7), 0.0), 1.0);
        assert_eq!(fade(k(4.0), 1.0), 1.0);
        assert_eq!(fade(k(2.0), 1.0), 0.0);
        assert!((fade(k(3.0), 1.0) - 0.5).abs() < 1e-4);
        let terms = wave_terms(&crate::WaterSettings::default().waves);
        let xz = Vec2::new(0.3, 0.2);
        assert_eq!(displace_lod(&terms, xz, 1.0, 0.0), displace(&terms, xz, 1.0));
        assert_eq!(displace_lod(&terms, xz, 1.0, 100.0), Vec3::new(0.3, 0.0, 0.2), "cells larger than every wave: flat");
    }

    #[test]
    fn normal_is_perpendicular_to_finite_difference_tangents() {
        let terms = wave_terms(&crate::WaterSettings::default().waves);
        let (xz, t, h) = (Vec2::new(1.3, -0.7), 2.5, 1e-3);
        let tx = displace(&terms, xz + Vec2::X * h, t) - displace(&terms, xz - Vec2::X * h, t);
        let tz = displace(&terms, xz + Vec2::Y * h, t) - displace(&terms, xz - Vec2::Y * h, t);
        let n = normal(&terms, xz, t);
        assert!(n.dot(tx.normalize()).abs() < 2e-3, "n·tx = {}", n.dot(tx.normalize()));
        assert!(n.dot(tz.normalize()).abs() < 2e-3, "n·tz = {}", n.dot(tz.normalize()));
        assert!(n.y > 0.0);
    }
}
