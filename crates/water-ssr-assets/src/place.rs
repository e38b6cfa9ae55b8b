//! Placing a model to float: up axis, scale to metres, centred footprint, bottom a draft
//! depth below the water.

use std::fmt;

use glam::Vec3;
use water_ssr::Mesh;

use crate::error::ModelErrorKind;
use crate::ModelOptions;

/// Length, in metres, the longest horizontal side is scaled to when no scale is given: the
/// embedded boat's length, so the default camera frames any model.
pub const FIT_LENGTH: f32 = 6.0;
/// Default draft as a fraction of the placed length (capped at half the placed height).
pub const DRAFT_FRACTION: f32 = 0.1;

/// Which model axis points up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UpAxis {
    /// +Y up: glTF's convention and most OBJ exporters' default.
    #[default]
    Y,
    /// +Z up: CAD tools, 3ds Max, some Blender exports.
    Z,
}

impl std::str::FromStr for UpAxis {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "y" => Ok(Self::Y),
            "z" => Ok(Self::Z),
            _ => Err(format!("`{s}` is not an up axis: use y or z")),
        }
    }
}

impl fmt::Display for UpAxis {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(match self {
            Self::Y => "y",
            Self::Z => "z",
        })
    }
}

/// What placement chose, for printing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The up axis used.
    pub up: UpAxis,
    /// Whether `up` was given (otherwise the default).
    pub up_given: bool,
    /// Model units to metres.
    pub scale: f32,
    /// Whether `scale` was given (otherwise fitted to [`FIT_LENGTH`]).
    pub scale_given: bool,
    /// Longest horizontal side in model units, before scaling.
    pub model_length: f32,
    /// Depth of the bottom below the water, metres.
    pub draft: f32,
    /// Whether `draft` was given.
    pub draft_given: bool,
    /// Placed size (x, y, z) in metres.
    pub size: Vec3,
    /// The point of the model (after turning it to +Y up, in model units) placed at the
    /// origin: the centre of its footprint, at its bottom.
    pub origin: Vec3,
}

impl fmt::Display for Placement {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let up = if self.up_given { "given" } else { "default; --up z for Z-up models" };
        write!(f, "up axis +{} ({up}); ", self.up.to_string().to_uppercase())?;
        if self.scale_given {
            write!(f, "scale {} (given); ", self.scale)?;
        } else {
            write!(f, "scale {:.6} (fits the {:.4}-unit length to {FIT_LENGTH} m; --scale to override); ", self.scale, self.model_length)?;
        }
        let draft = if self.draft_given { "given" } else { "default" };
        write!(f, "draft {:.3} m ({draft}); size {:.2} x {:.2} x {:.2} m", self.draft, self.size.x, self.size.y, self.size.z)
    }
}

impl Placement {
    /// Turns, scales and moves `mesh` (in model units and axes) as the model was placed: a
    /// water-clip mesh made for the model lands where the model did.
    pub fn apply(&self, mesh: &mut Mesh) {
        turn_up(mesh, self.up);
        self.apply_turned(mesh);
    }

    /// [`Self::apply`] on a mesh already turned to +Y up.
    fn apply_turned(&self, mesh: &mut Mesh) {
        for v in &mut mesh.vertices {
            v.position = ((Vec3::from(v.position) - self.origin) * self.scale - Vec3::Y * self.draft).to_array();
        }
    }
}

/// Turns a Z-up mesh to Y up (-90° about X: +Z becomes +Y, +Y becomes -Z).
fn turn_up(mesh: &mut Mesh, up: UpAxis) {
    if up == UpAxis::Z {
        for v in &mut mesh.vertices {
            v.position = [v.position[0], v.position[2], -v.position[1]];
            v.normal = [v.normal[0], v.normal[2], -v.normal[1]];
        }
    }
}

/// Rotates, scales and moves `mesh` so its footprint is centred on the origin and its bottom
/// sits `draft` below y = 0.
pub fn place(mut mesh: Mesh, options: &ModelOptions) -> Result<(Mesh, Placement), ModelErrorKind> {
    let up = options.up.unwrap_or_default();
    turn_up(&mut mesh, up);
    let (lo, hi) = mesh.bounds().ok_or(ModelErrorKind::Empty(String::new()))?;
    let extent = hi - lo;
    let length = extent.x.max(extent.z);
    if !(extent.is_finite() && length > 0.0 && length.is_normal()) {
        return Err(ModelErrorKind::Degenerate(extent.to_array()));
    }
    let scale = match options.scale {
        Some(s) if !(s.is_finite() && s > 0.0) => {
            return Err(ModelErrorKind::Placement { option: "scale", value: s, allowed: "must be a finite number greater than 0" })
        }
        Some(s) => s,
        None => FIT_LENGTH / length,
    };
    let size = extent * scale;
    if !(size.is_finite() && size.max_element() <= 1e5) {
        return Err(ModelErrorKind::Placement { option: "scale", value: scale, allowed: "must leave the model at most 100 km across" });
    }
    let draft = match options.draft {
        Some(d) if !(d.is_finite() && (0.0..=size.y).contains(&d)) => {
            return Err(ModelErrorKind::Placement { option: "draft", value: d, allowed: "must be between 0 and the placed model's height" })
        }
        Some(d) => d,
        None => (DRAFT_FRACTION * size.x.max(size.z)).min(0.5 * size.y),
    };
    let origin = Vec3::new(0.5 * (lo.x + hi.x), lo.y, 0.5 * (lo.z + hi.z));
    let placement = Placement {
        up,
        up_given: options.up.is_some(),
        scale,
        scale_given: options.scale.is_some(),
        model_length: length,
        draft,
        draft_given: options.draft.is_some(),
        size,
        origin,
    };
    placement.apply_turned(&mut mesh);
    Ok((mesh, placement))
}

/// Bow, stern, both sides and centre of the placed footprint, at y = 0 (as the embedded
/// boat's float points).
pub fn float_points(mesh: &Mesh) -> Vec<Vec3> {
    let Some((lo, hi)) = mesh.bounds() else { return Vec::new() };
    let (hx, hz) = (0.4 * (hi.x - lo.x), 0.4 * (hi.z - lo.z));
    vec![Vec3::new(hx, 0.0, 0.0), Vec3::new(-hx, 0.0, 0.0), Vec3::new(0.0, 0.0, hz), Vec3::new(0.0, 0.0, -hz), Vec3::ZERO]
}

#[cfg(test)]
mod tests {
    use super::*;
    use water_ssr::Vertex;

    fn boxy(lo: Vec3, hi: Vec3) -> Mesh {
        let mut m = Mesh::default();
        m.cuboid(lo, hi, [1.0; 3]);
        m
    }

    #[test]
    fn fits_length_and_sets_draft() {
        // A 600 x 100 x 200 "centimetre" box, Y up.
        let (m, p) = place(boxy(Vec3::new(100.0, 50.0, 0.0), Vec3::new(700.0, 150.0, 200.0)), &ModelOptions::default()).unwrap();
        assert!((p.scale - 0.01).abs() < 1e-6);
        let (lo, hi) = m.bounds().unwrap();
        assert!((lo - Vec3::new(-3.0, -0.5, -1.0)).abs().max_element() < 1e-4, "{lo}");
        assert!((hi - Vec3::new(3.0, 0.5, 1.0)).abs().max_element() < 1e-4, "{hi}");
        // Draft: 10% of 6 m = 0.6 m, capped at half the 1 m height.
        assert!((p.draft - 0.5).abs() < 1e-6);
        assert!(!p.scale_given && !p.up_given);
    }

    #[test]
    fn z_up_and_overrides() {
        let options = ModelOptions { scale: Some(2.0), up: Some(UpAxis::Z), draft: Some(0.25), ..Default::default() };
        let (m, p) = place(boxy(Vec3::ZERO, Vec3::new(3.0, 1.0, 0.5)), &options).unwrap();
        let (lo, hi) = m.bounds().unwrap();
        // Z (0.5 tall) became the height: 1 m after scaling, bottom 0.25 below the water.
        assert!((hi.y - lo.y - 1.0).abs() < 1e-5 && (lo.y + 0.25).abs() < 1e-6);
        assert!((hi.z - lo.z - 2.0).abs() < 1e-5);
        assert_eq!((p.scale, p.draft, p.up), (2.0, 0.25, UpAxis::Z));
        let n = m.vertices.iter().map(|v: &Vertex| Vec3::from(v.normal)).find(|n| n.y > 0.9);
        assert!(n.is_some(), "the +Z face normal turned into +Y");
    }

    #[test]
    fn bad_options_and_degenerate_models() {
        for scale in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            let r = place(boxy(Vec3::ZERO, Vec3::ONE), &ModelOptions { scale: Some(scale), ..Default::default() });
            assert!(matches!(r, Err(ModelErrorKind::Placement { option: "scale", .. })), "{scale}");
        }
        let r = place(boxy(Vec3::ZERO, Vec3::ONE), &ModelOptions { draft: Some(10.0), ..Default::default() });
        assert!(matches!(r, Err(ModelErrorKind::Placement { option: "draft", .. })));
        // A vertical line has no horizontal length.
        let r = place(boxy(Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0)), &ModelOptions::default());
        assert!(matches!(r, Err(ModelErrorKind::Degenerate(_))));
    }
}
