//! The water mesh: a square grid of rest positions whose spacing grows with distance from
//! the centre, fine near the boat and reaching the horizon with few vertices.

use glam::Vec2;

/// Rest (undisplaced) XZ positions and triangle indices of the water grid.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterGrid {
    /// `(resolution + 1)^2` rest positions, row after row.
    pub positions: Vec<Vec2>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
}

/// Maps `s` in [-1, 1] to a coordinate in [-extent, extent] that is linear near 0 and
/// exponential outwards: `sign(s) * w * (e^(k|s|) - 1)` with `w (e^k - 1) = extent`.
fn spread(s: f32, extent: f32) -> f32 {
    let (k, w) = spread_constants(extent);
    s.signum() * w * (k * s.abs()).exp_m1()
}

/// `k` and `w` of [`spread`] for `extent` (`water_mesh.wgsl` receives them).
pub(crate) fn spread_constants(extent: f32) -> (f32, f32) {
    let k = (extent / 2.0).ln().clamp(0.01, 7.0);
    (k, extent / k.exp_m1())
}

/// The grid with `resolution` cells per side over `[-extent, extent]^2`.
pub fn water_grid(resolution: u32, extent: f32) -> WaterGrid {
    let n = resolution;
    let coord = |i: u32| spread(2.0 * i as f32 / n as f32 - 1.0, extent);
    let axis: Vec<f32> = (0..=n).map(coord).collect();
    let positions = axis.iter().flat_map(|&z| axis.iter().map(move |&x| Vec2::new(x, z))).collect();
    let indices = super::water_mesh::GridShape { columns: n, rows: n }.indices();
    WaterGrid { positions, indices }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_spans_extent_and_is_fine_at_the_centre() {
        let g = water_grid(512, 4000.0);
        assert_eq!(g.positions.len(), 513 * 513);
        assert_eq!(g.indices.len(), 512 * 512 * 6);
        assert!((g.positions[0].x + 4000.0).abs() < 1e-2);
        assert!((g.positions[512].x - 4000.0).abs() < 1e-2);
        let centre_spacing = g.positions[257].x - g.positions[256].x;
        assert!(centre_spacing < 0.15, "spacing at the boat {centre_spacing} m");
    }
}
