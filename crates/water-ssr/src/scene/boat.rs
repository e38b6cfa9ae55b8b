//! The embedded default boat: an open wooden-decked hull with real wall thickness (its inside
//! is what the seed's Fig. 7 wrongly shows in the water), a foredeck, a cabin, a mast, a sail
//! and a flag. Units are metres; +X is the bow, the waterline is y = 0.

use glam::Vec3;

use super::mesh::Mesh;

const HALF_LENGTH: f32 = 3.0;
const WALL: f32 = 0.08;
const BOTTOM: f32 = 0.1;
const STATIONS: u32 = 48;
const ROWS: u32 = 12;

const RED: [f32; 3] = [0.50, 0.05, 0.035];
const WHITE: [f32; 3] = [0.80, 0.80, 0.76];
const WOOD: [f32; 3] = [0.42, 0.24, 0.10];
const DECK: [f32; 3] = [0.62, 0.44, 0.22];
const ROOF: [f32; 3] = [0.06, 0.13, 0.38];
const GLASS: [f32; 3] = [0.03, 0.05, 0.07];
const MAST: [f32; 3] = [0.30, 0.19, 0.09];
const SAIL: [f32; 3] = [0.88, 0.86, 0.78];
const FLAG: [f32; 3] = [0.80, 0.08, 0.04];

/// Half the beam at station `u` in [-1, 1] (stern to bow): pointed bow, wide transom.
fn half_width(u: f32) -> f32 {
    let bow = u.clamp(0.0, 1.0);
    let stern = (-u).clamp(0.0, 1.0);
    1.15 * (1.0 - bow.powf(2.2)).max(0.0).powf(0.6) * (1.0 - 0.12 * stern * stern)
}

fn keel(u: f32) -> f32 {
    -0.75 + 0.55 * u.max(0.0).powi(3) + 0.1 * (-u).max(0.0).powi(2)
}

fn sheer(u: f32) -> f32 {
    0.55 + 0.3 * u.max(0.0).powi(2)
}

/// A point on a hull surface: station `u`, girth `v` in [0, 1] from keel to gunwale, `side`
/// ±1, shrunk inward by `wall` (sides) and `bottom` (keel) for the inner surface.
fn hull_point(u: f32, v: f32, side: f32, wall: f32, bottom: f32) -> Vec3 {
    let hw = (half_width(u) - wall).max(0.0);
    let k = keel(u) + bottom;
    let a = v * std::f32::consts::FRAC_PI_2;
    Vec3::new(HALF_LENGTH * u, k + (sheer(u) - k) * (1.0 - a.cos()), side * hw * a.sin())
}

/// Station of the inner surface: it starts a wall's thickness forward of the transom.
fn inner_u(s: f32) -> f32 {
    -1.0 + WALL / HALF_LENGTH + s * (2.0 - WALL / HALF_LENGTH)
}

/// The boat mesh and its water-clip cap (the opening of the hull at gunwale height).
pub fn default_boat() -> (Mesh, Mesh) {
    let mut m = Mesh::default();
    hull(&mut m);
    superstructure(&mut m);
    (m, cap())
}

fn hull(m: &mut Mesh) {
    for side in [1.0, -1.0] {
        let outer = |s: f32, v: f32| hull_point(2.0 * s - 1.0, v, side, 0.0, 0.0);
        m.grid(STATIONS, ROWS, RED, |s, v| outer(s, 0.78 * v));
        m.grid(STATIONS, 3, WHITE, |s, v| outer(s, 0.78 + 0.22 * v));
        m.grid(STATIONS, ROWS, WOOD, |s, v| hull_point(inner_u(s), v, side, WALL, BOTTOM));
        // Gunwale rim joining the outer and inner top edges.
        m.grid(STATIONS, 1, WHITE, |s, t| {
            hull_point(2.0 * s - 1.0, 1.0, side, 0.0, 0.0).lerp(hull_point(inner_u(s), 1.0, side, WALL, BOTTOM), t)
        });
    }
    // Transom: outer and inner walls, and its rim.
    let section = |u: f32, wall: f32, bottom: f32| -> Vec<Vec3> {
        (0..=2 * ROWS)
            .map(|i| {
                let t = i as f32 / ROWS as f32 - 1.0;
                hull_point(u, t.abs(), t.signum(), wall, bottom)
            })
            .collect()
    };
    let outer = section(-1.0, 0.0, 0.0);
    let inner = section(inner_u(0.0), WALL, BOTTOM);
    m.fan(Vec3::new(-HALF_LENGTH, sheer(-1.0), 0.0), &outer, RED);
    m.fan(Vec3::new(inner[0].x, sheer(inner_u(0.0)), 0.0), &inner, WOOD);
    let (o0, o1, i0, i1) = (outer[0], outer[outer.len() - 1], inner[0], inner[inner.len() - 1]);
    m.quad(o0, o1, i1, i0, WHITE);
    // Foredeck over the front of the opening, just below the rim.
    m.grid(16, 1, DECK, |s, t| {
        let u = inner_u(0.72 + 0.28 * s);
        hull_point(u, 1.0, 1.0, WALL, BOTTOM).lerp(hull_point(u, 1.0, -1.0, WALL, BOTTOM), t) - Vec3::Y * 0.03
    });
}

fn superstructure(m: &mut Mesh) {
    m.cuboid(Vec3::new(-2.1, -0.1, -0.72), Vec3::new(-0.5, 1.35, 0.72), WHITE);
    m.cuboid(Vec3::new(-2.25, 1.35, -0.84), Vec3::new(-0.35, 1.45, 0.84), ROOF);
    for z in [0.725_f32, -0.725] {
        let (z0, z1) = (z.min(z + z.signum() * 0.02), z.max(z + z.signum() * 0.02));
        m.cuboid(Vec3::new(-1.9, 0.85, z0), Vec3::new(-0.7, 1.12, z1), GLASS);
    }
    m.cuboid(Vec3::new(-0.505, 0.85, -0.5), Vec3::new(-0.48, 1.12, 0.5), GLASS);
    m.cuboid(Vec3::new(0.55, -0.3, -0.07), Vec3::new(0.69, 4.3, 0.07), MAST);
    m.cuboid(Vec3::new(-0.3, 1.72, -0.045), Vec3::new(0.6, 1.8, 0.045), MAST);
    m.triangle(Vec3::new(0.5, 1.85, 0.0), Vec3::new(0.5, 4.15, 0.0), Vec3::new(-0.25, 1.85, 0.0), SAIL);
    m.triangle(Vec3::new(0.62, 4.28, 0.0), Vec3::new(0.62, 3.98, 0.0), Vec3::new(1.2, 4.13, 0.0), FLAG);
}

fn cap() -> Mesh {
    let mut c = Mesh::default();
    c.grid(STATIONS, 1, WHITE, |s, t| {
        let u = inner_u(s);
        hull_point(u, 1.0, 1.0, WALL, BOTTOM).lerp(hull_point(u, 1.0, -1.0, WALL, BOTTOM), t)
    });
    c
}

/// Points on the hull bottom where the floating boat samples the waves: bow, stern, port,
/// starboard, centre. Object space, y = 0.
pub fn float_points() -> [Vec3; 5] {
    [
        Vec3::new(0.8 * HALF_LENGTH, 0.0, 0.0),
        Vec3::new(-0.9 * HALF_LENGTH, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.9),
        Vec3::new(0.0, 0.0, -0.9),
        Vec3::ZERO,
    ]
}
