//! The textured test boat, written by this helper (no binary test data is checked in): a
//! box hull 4 x 1.4 x 1.4 model units whose two long sides are one quad each, textured with
//! a 2 x 2 checkerboard PNG of [`ORANGE`] and [`TEAL`] squares through `KHR_texture_transform`
//! (scale 2 along u, so that the sides show four columns: wrap S repeats, wrap T clamps);
//! its deck, bottom and ends are a second, untextured primitive. The same bytes come out on
//! every run.
//!
//! One quad per side means that the old loader, which baked the texture into the vertex
//! colours, drew each side in a single corner colour: the squares can only appear if the
//! texture is sampled per fragment.

// Each test crate that includes this module uses a different part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Top-left square of the checkerboard (sRGB).
pub const ORANGE: [u8; 3] = [235, 130, 30];
/// The other squares' colour (sRGB).
pub const TEAL: [u8; 3] = [20, 150, 170];
/// Texels per square side.
const SQUARE: u32 = 4;
/// Half the hull's length, model units (x).
const HALF_LENGTH: f32 = 2.0;
/// Half the beam (z).
const HALF_BEAM: f32 = 0.7;
/// Keel and deck heights (y).
const KEEL: f32 = -0.6;
const DECK: f32 = 0.8;
/// The untextured primitive's base-colour factor.
pub const HULL_FACTOR: [f32; 3] = [0.35, 0.38, 0.42];
/// The textured material's base-colour factor, multiplied into the texture.
pub const SIDE_FACTOR: [f32; 3] = [1.0, 0.95, 0.9];

/// An 8 x 8 PNG: 2 x 2 squares, orange at top left and bottom right.
pub fn checker_png() -> Vec<u8> {
    let image =
        image::RgbImage::from_fn(2 * SQUARE, 2 * SQUARE, |x, y| image::Rgb(if (x / SQUARE + y / SQUARE) % 2 == 0 { ORANGE } else { TEAL }));
    let mut bytes = std::io::Cursor::new(Vec::new());
    image.write_to(&mut bytes, image::ImageFormat::Png).unwrap();
    bytes.into_inner()
}

/// A quad's four corners and its normal.
type Quad = ([[f32; 3]; 4], [f32; 3]);

fn quads() -> (Vec<Quad>, Vec<Quad>) {
    let (x0, x1, z0, z1, y0, y1) = (-HALF_LENGTH, HALF_LENGTH, -HALF_BEAM, HALF_BEAM, KEEL, DECK);
    // Corners run top left, top right, bottom right, bottom left as seen from outside, as the
    // texture coordinates (0, 0) (1, 0) (1, 1) (0, 1) do: the image's top is the deck edge.
    let sides = vec![
        ([[x0, y1, z1], [x1, y1, z1], [x1, y0, z1], [x0, y0, z1]], [0.0, 0.0, 1.0]),
        ([[x1, y1, z0], [x0, y1, z0], [x0, y0, z0], [x1, y0, z0]], [0.0, 0.0, -1.0]),
    ];
    let rest = vec![
        ([[x0, y1, z0], [x1, y1, z0], [x1, y1, z1], [x0, y1, z1]], [0.0, 1.0, 0.0]),
        ([[x0, y0, z1], [x1, y0, z1], [x1, y0, z0], [x0, y0, z0]], [0.0, -1.0, 0.0]),
        ([[x1, y1, z1], [x1, y1, z0], [x1, y0, z0], [x1, y0, z1]], [1.0, 0.0, 0.0]),
        ([[x0, y1, z0], [x0, y1, z1], [x0, y0, z1], [x0, y0, z0]], [-1.0, 0.0, 0.0]),
    ];
    (sides, rest)
}

/// Appends little-endian f32s and returns the (offset, length) of what was written.
fn push_f32(bin: &mut Vec<u8>, values: impl IntoIterator<Item = f32>) -> (usize, usize) {
    let start = bin.len();
    values.into_iter().for_each(|v| bin.extend_from_slice(&v.to_le_bytes()));
    (start, bin.len() - start)
}

/// Writes `checker-boat.gltf`, `checker-boat.bin` and `checker.png` into `dir` and returns the
/// glTF's path. `required` lists `KHR_texture_transform` in `extensionsRequired`.
pub fn write_checker_boat(dir: &Path, required: bool) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let (sides, rest) = quads();
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut add = |(offset, length): (usize, usize), count: usize, kind: &str, component: u32| {
        views.push(format!(r#"{{"buffer": 0, "byteOffset": {offset}, "byteLength": {length}}}"#));
        accessors
            .push(format!(r#"{{"bufferView": {}, "componentType": {component}, "count": {count}, "type": "{kind}"}}"#, views.len() - 1));
        accessors.len() - 1
    };
    let mut primitive = |bin: &mut Vec<u8>, quads: &[Quad], uvs: bool| {
        let positions = push_f32(bin, quads.iter().flat_map(|(c, _)| c.iter().flatten().copied()));
        let p = add(positions, 4 * quads.len(), "VEC3", 5126);
        let normals = push_f32(bin, quads.iter().flat_map(|(_, n)| (0..4).flat_map(move |_| *n)));
        let n = add(normals, 4 * quads.len(), "VEC3", 5126);
        let mut attributes = format!(r#""POSITION": {p}, "NORMAL": {n}"#);
        if uvs {
            let corners = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
            let uv = push_f32(bin, quads.iter().flat_map(|_| corners.iter().flatten().copied()));
            attributes += &format!(r#", "TEXCOORD_0": {}"#, add(uv, 4 * quads.len(), "VEC2", 5126));
        }
        let start = bin.len();
        for q in 0..quads.len() as u32 {
            for i in [0, 1, 2, 0, 2, 3] {
                bin.extend_from_slice(&(4 * q + i).to_le_bytes());
            }
        }
        let i = add((start, bin.len() - start), 6 * quads.len(), "SCALAR", 5125);
        (attributes, i)
    };
    let (side_attributes, side_indices) = primitive(&mut bin, &sides, true);
    let (rest_attributes, rest_indices) = primitive(&mut bin, &rest, false);
    let required = if required { r#", "extensionsRequired": ["KHR_texture_transform"]"# } else { "" };
    let [sr, sg, sb] = SIDE_FACTOR;
    let [hr, hg, hb] = HULL_FACTOR;
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "water-ssr-assets tests/checker"}},
  "extensionsUsed": ["KHR_texture_transform"]{required},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [
    {{"attributes": {{{side_attributes}}}, "indices": {side_indices}, "material": 0}},
    {{"attributes": {{{rest_attributes}}}, "indices": {rest_indices}, "material": 1}}
  ]}}],
  "materials": [
    {{"name": "checker sides", "pbrMetallicRoughness": {{"baseColorFactor": [{sr}, {sg}, {sb}, 1.0],
      "baseColorTexture": {{"index": 0, "extensions": {{"KHR_texture_transform": {{"scale": [2.0, 1.0]}}}}}}}}}},
    {{"name": "hull", "pbrMetallicRoughness": {{"baseColorFactor": [{hr}, {hg}, {hb}, 1.0]}}}}
  ],
  "textures": [{{"source": 0, "sampler": 0}}],
  "samplers": [{{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 33071}}],
  "images": [{{"uri": "checker.png"}}],
  "buffers": [{{"uri": "checker-boat.bin", "byteLength": {}}}],
  "bufferViews": [{}],
  "accessors": [{}]
}}
"#,
        bin.len(),
        views.join(", "),
        accessors.join(", ")
    );
    std::fs::write(dir.join("checker-boat.bin"), &bin).unwrap();
    std::fs::write(dir.join("checker.png"), checker_png()).unwrap();
    let path = dir.join("checker-boat.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

/// The checker's two colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Square {
    /// [`ORANGE`].
    Orange,
    /// [`TEAL`].
    Teal,
}

/// Which checker square a lit, linear RGB colour shows, by hue: orange has over twice as
/// much red as blue, teal the other way round (lighting scales both; the sky's ambient light
/// tints little). `None` for the rest: the untextured hull ([`HULL_FACTOR`]), the sides'
/// factor alone ([`SIDE_FACTOR`]), highlights, the sky.
pub fn square(linear: [f32; 3]) -> Option<Square> {
    let [r, _, b] = linear;
    if r > 2.0 * b {
        Some(Square::Orange)
    } else if b > 2.0 * r {
        Some(Square::Teal)
    } else {
        None
    }
}
