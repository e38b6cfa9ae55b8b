//! Good models (tests/data/models, made by tests/data/generate.py): the same skiff as GLB,
//! as .gltf with an external buffer and image, and as .gltf with data URIs; the same hull as
//! a Z-up centimetre OBJ with an MTL, and without its MTL. Also the checker boat
//! (tests/checker), written per run.

mod checker;

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use water_ssr::{Mesh, Vertex, Wrap};
use water_ssr_assets::{load_model, ClipOption, ClipReport, LoadedModel, ModelOptions, UpAxis, FIT_LENGTH};

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/models")
}

/// Scale 1 and a draft equal to the keel depth: model coordinates are kept (the footprint
/// is already centred), so the file's own numbers can be checked.
fn as_authored() -> ModelOptions {
    ModelOptions { scale: Some(1.0), draft: Some(0.8), ..Default::default() }
}

fn load(name: &str, options: &ModelOptions) -> LoadedModel {
    load_model(&models().join(name), options).unwrap_or_else(|e| panic!("{e}"))
}

fn srgb(c: [u8; 3]) -> Vec3 {
    Vec3::from(c.map(|v| {
        let s = v as f32 / 255.0;
        if s <= 0.04045 {
            s / 12.92
        } else {
            ((s + 0.055) / 1.055).powf(2.4)
        }
    }))
}

const RED: [u8; 3] = [170, 30, 25];
const BLUE: [u8; 3] = [40, 60, 160];
const CABIN: [f32; 3] = [0.8, 0.8, 0.75];
const MAST: [f32; 3] = [0.3, 0.2, 0.1];
const DECK: [f32; 3] = [0.45, 0.28, 0.12];

fn with_color(mesh: &Mesh, color: [f32; 3]) -> Vec<Vertex> {
    mesh.vertices.iter().filter(|v| v.color == color).copied().collect()
}

fn bounds(vs: &[Vertex]) -> (Vec3, Vec3) {
    vs.iter().map(|v| Vec3::from(v.position)).fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(p), hi.max(p)))
}

#[test]
fn glb_external_and_embedded_gltf_give_the_same_mesh() {
    let glb = load("skiff.glb", &ModelOptions::default());
    for name in ["skiff.gltf", "skiff-embedded.gltf"] {
        let other = load(name, &ModelOptions::default());
        assert_eq!(other.mesh, glb.mesh, "{name} differs from skiff.glb");
        assert_eq!(other.stats, glb.stats);
    }
    // Hull + deck, cabin, mast: 4 primitives, 1 texture.
    assert_eq!((glb.stats.parts, glb.stats.textures), (4, 1));
    assert!(glb.warnings.is_empty(), "{:?}", glb.warnings);
}

#[test]
fn node_transforms_place_the_cabin() {
    let m = load("skiff.glb", &as_authored());
    // Unit cube [-0.5, 0.5] x [0, 1] x [-0.5, 0.5], scaled (0.9, 0.7, 1.2), turned 90 degrees
    // about +Y ((x, z) -> (z, -x)), moved by (-0.6, 0.2, 0).
    let (lo, hi) = bounds(&with_color(&m.mesh, CABIN));
    assert!((lo - Vec3::new(-1.2, 0.2, -0.45)).abs().max_element() < 1e-5, "cabin min {lo}");
    assert!((hi - Vec3::new(0.0, 0.9, 0.45)).abs().max_element() < 1e-5, "cabin max {hi}");
    // The mast node has a matrix: translation (0.5, 0.2, 0).
    let (lo, hi) = bounds(&with_color(&m.mesh, MAST));
    assert!((lo - Vec3::new(0.46, 0.2, -0.04)).abs().max_element() < 1e-5 && (hi.y - 2.6).abs() < 1e-5, "mast {lo} {hi}");
}

/// Every triangle of `color` has normals perpendicular to its edges, up to sign.
fn assert_face_normals(mesh: &Mesh, color: [f32; 3]) -> usize {
    let mut n = 0;
    for tri in mesh.indices.chunks_exact(3) {
        let v = [tri[0], tri[1], tri[2]].map(|i| mesh.vertices[i as usize]);
        if v[0].color != color {
            continue;
        }
        let p = v.map(|v| Vec3::from(v.position));
        let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
        for vert in v {
            let normal = Vec3::from(vert.normal);
            assert!((normal.length() - 1.0).abs() < 1e-5);
            assert!(normal.dot(face).abs() > 0.9999, "normal {normal} is not the face normal {face}");
        }
        n += 1;
    }
    n
}

#[test]
fn normals_are_transformed_or_generated() {
    let m = load("skiff.glb", &as_authored());
    // The cabin's normals come from the file through a non-uniform scale: the inverse
    // transpose keeps them perpendicular to the faces.
    assert_eq!(assert_face_normals(&m.mesh, CABIN), 12);
    // The mast has no normals: flat ones are generated, three vertices per triangle.
    assert_eq!(assert_face_normals(&m.mesh, MAST), 12);
    assert_eq!(with_color(&m.mesh, MAST).len(), 36);
}

/// The albedo the renderer draws at the keel and at the bow's sheer: the vertex colour times
/// the hull's texture at the vertex's coordinate (the hull is the only textured part).
fn hull_colors_at_keel_and_sheer(m: &LoadedModel) -> (Vec3, Vec3) {
    let [texture] = m.mesh.textures.as_slice() else { panic!("one texture expected: {:?}", m.mesh.textures.len()) };
    let albedo = |v: &Vertex| Vec3::from(v.color) * texture.sample(Vec2::from(v.uv));
    // The keel line is the lowest part of the hull; the texture's bottom rows are red there.
    let (lo, _) = m.mesh.bounds().unwrap();
    let keel = m.mesh.vertices.iter().find(|v| (v.position[1] - lo.y).abs() < 1e-4).unwrap();
    // The bow's sheer is the highest hull point; the texture's top rows are blue there.
    let hull = m.mesh.vertices.iter().filter(|v| ![CABIN, MAST, DECK].contains(&v.color));
    let bow = hull.max_by(|a, b| a.position[1].total_cmp(&b.position[1])).unwrap();
    (albedo(keel), albedo(bow))
}

#[test]
fn base_colour_texture_is_sampled_through_the_vertex_coordinates() {
    let m = load("skiff.glb", &as_authored());
    let (keel, sheer) = hull_colors_at_keel_and_sheer(&m);
    assert!((keel - srgb(RED)).abs().max_element() < 1e-5, "keel {keel} vs red {}", srgb(RED));
    assert!((sheer - srgb(BLUE)).abs().max_element() < 1e-5, "sheer {sheer} vs blue {}", srgb(BLUE));
    // The texture is kept, not baked: the hull's vertices carry the (white) factor.
    assert!(m.mesh.vertices.iter().any(|v| v.color == [1.0; 3]));
    // The deck's base-colour factor, untextured: the hull is one textured draw, the rest
    // untextured ones.
    assert!(m.mesh.vertices.iter().any(|v| v.color == DECK));
    let draws = m.mesh.draws();
    assert_eq!(draws.iter().filter(|d| d.texture == Some(0)).count(), 1, "{draws:?}");
    assert_eq!(draws.last().unwrap().indices.end as usize, m.mesh.indices.len());
}

#[test]
fn default_placement_floats_the_model() {
    let m = load("skiff.glb", &ModelOptions::default());
    let (lo, hi) = m.mesh.bounds().unwrap();
    let p = m.placement;
    // The 4 m long skiff is fitted to 6 m.
    assert!((p.scale - FIT_LENGTH / 4.0).abs() < 1e-4 && !p.scale_given, "{p}");
    assert!(((hi.x - lo.x).max(hi.z - lo.z) - FIT_LENGTH).abs() < 1e-4);
    assert!((lo.y + p.draft).abs() < 1e-5 && p.draft > 0.0, "bottom {} draft {}", lo.y, p.draft);
    assert!((0.5 * (lo.x + hi.x)).abs() < 1e-5 && (0.5 * (lo.z + hi.z)).abs() < 1e-5, "footprint not centred");
    assert_eq!(m.float_points.len(), 5);
    assert!(m.float_points.iter().all(|f| f.y == 0.0 && f.x > lo.x && f.x < hi.x && f.z > lo.z && f.z < hi.z));
    let text = p.to_string();
    assert!(text.contains("scale 1.5") && text.contains("--scale") && text.contains("up axis +Y"), "{text}");
}

#[test]
fn obj_with_mtl_matches_the_gltf_hull() {
    // The OBJ is the skiff's hull and deck, Z up, in centimetres.
    let obj = load("dinghy.obj", &ModelOptions { up: Some(UpAxis::Z), scale: Some(0.01), draft: Some(0.8), ..Default::default() });
    assert!(obj.warnings.is_empty(), "{:?}", obj.warnings);
    let gltf = load("skiff.glb", &as_authored());
    let hull: Vec<Vertex> = gltf.mesh.vertices.iter().filter(|v| v.color != CABIN && v.color != MAST).copied().collect();
    let ((a_lo, a_hi), (b_lo, b_hi)) = (obj.mesh.bounds().unwrap(), bounds(&hull));
    assert!(
        (a_lo - b_lo).abs().max_element() < 1e-3 && (a_hi - b_hi).abs().max_element() < 1e-3,
        "OBJ {a_lo}..{a_hi} vs glTF hull {b_lo}..{b_hi}"
    );
    assert_eq!(obj.mesh.triangle_count(), gltf.mesh.triangle_count() - 24);
    let (keel, sheer) = hull_colors_at_keel_and_sheer(&obj);
    assert!((keel - srgb(RED)).abs().max_element() < 1e-5, "keel {keel}");
    assert!((sheer - srgb(BLUE)).abs().max_element() < 1e-5, "sheer {sheer}");
    assert_eq!(obj.stats.textures, 1);
}

#[test]
fn obj_without_its_mtl_loads_grey_with_a_warning() {
    let m = load("dinghy-no-mtl.obj", &ModelOptions { up: Some(UpAxis::Z), ..Default::default() });
    assert_eq!(m.warnings.len(), 1, "{:?}", m.warnings);
    assert!(m.warnings[0].contains("missing.mtl") && m.warnings[0].contains("without its materials"), "{}", m.warnings[0]);
    assert!(m.mesh.vertices.iter().all(|v| v.color == [0.7; 3]));
    assert!(m.mesh.triangle_count() > 0);
}

#[test]
fn z_up_is_an_override_not_a_guess() {
    // Read as Y-up, the Z-up dinghy lies on its side: its "height" is its beam.
    let wrong = load("dinghy.obj", &ModelOptions { scale: Some(0.01), ..Default::default() });
    let right = load("dinghy.obj", &ModelOptions { scale: Some(0.01), up: Some(UpAxis::Z), ..Default::default() });
    let size = |m: &LoadedModel| m.placement.size;
    assert!((size(&wrong).y - 1.6).abs() < 1e-3, "{}", size(&wrong));
    assert!((size(&right).y - 1.15).abs() < 1e-3 && (size(&right).z - 1.6).abs() < 1e-3, "{}", size(&right));
    assert_eq!((wrong.placement.up, wrong.placement.up_given), (UpAxis::Y, false));
}

/// Missing and undecodable images (tests/data/damaged): each is warned about once, naming
/// the image, and its parts are drawn untextured with their colour factor (0.5, 0.25, 1).
#[test]
fn missing_and_corrupt_textures_are_warnings_and_the_parts_are_drawn_untextured() {
    let damaged = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/damaged");
    let cases = [
        (
            "corrupt-texture.gltf",
            2,
            vec!["image 0: ", "; the parts using it are drawn without it (base colour factor and vertex colours only)"],
        ),
        ("missing-texture.gltf", 1, vec!["cannot read image 0 (", "no-such-image.png): ", "; the parts using it are drawn without it"]),
        (
            "corrupt-texture.obj",
            1,
            vec!["the texture ", "corrupt-texture.png of material `broken`: ", "; the material's colour is used without it"],
        ),
    ];
    for (name, parts, says) in cases {
        let m = load_model(&damaged.join(name), &ModelOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(m.warnings.len(), 1, "{name}: once per image: {:?}", m.warnings);
        for s in says {
            assert!(m.warnings[0].contains(s), "{name}: the warning should say `{s}`: {}", m.warnings[0]);
        }
        assert_eq!((m.stats.parts, m.stats.textures), (parts, 0), "{name}");
        assert!(m.mesh.textures.is_empty() && m.mesh.draws().iter().all(|d| d.texture.is_none()), "{name}: drawn untextured");
        assert!(m.mesh.vertices.iter().all(|v| v.color == [0.5, 0.25, 1.0]), "{name}: the colour factor still applies");
    }
}

#[test]
fn a_loaded_model_replaces_the_boat_and_its_clip() {
    let mut scene = water_ssr::Scene::default();
    let m = load("skiff.glb", &ModelOptions::default());
    let mesh = m.mesh.clone();
    // The skiff has no transom: its stern is open down to the keel, which no cap can close.
    assert!(matches!(&m.clip_report, ClipReport::NotCapped(why) if why.contains("reaches down to the water")), "{}", m.clip_report);
    m.apply_to(&mut scene);
    assert_eq!(scene.boat, mesh);
    assert!(scene.water_clip.vertices.is_empty(), "the built-in boat's cap is not kept for another model");
    assert_eq!(scene.float_points.len(), 5);
    scene.validate().unwrap();
}

/// Placed: scale 1.5 (4 m to 6 m), draft 0.6 m, so model y maps to 1.5 (y + 0.8) - 0.6; the
/// rim's lowest point (model y 0.21, amidships and aft) is at 0.915 m.
const OPEN_HULL_RIM: f32 = 0.915;

#[test]
fn the_open_hull_is_capped_below_its_rim_and_the_mast_is_not() {
    let m = load("open-hull.glb", &ModelOptions::default());
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    let ClipReport::Automatic { low, high, loops, triangles } = m.clip_report.clone() else { panic!("{}", m.clip_report) };
    // Just below the rim: 0.2% of the 6 m length.
    assert!((low - (OPEN_HULL_RIM - 0.012)).abs() < 1e-3 && low == high, "{low} {high}");
    assert_eq!((loops, triangles), (1, m.clip.triangle_count()));
    let (lo, hi) = m.clip.bounds().unwrap();
    // Transom to bow, side to side, inside the hull (the beam is 2.4 m).
    assert!((lo.x + 3.0).abs() < 0.01 && hi.x > 2.9 && hi.x <= 3.0001, "{lo} {hi}");
    assert!(hi.z > 1.15 && hi.z <= 1.2 && (lo.z + hi.z).abs() < 1e-3, "{lo} {hi}");
    // The mast (9 cm square, at x = 0) rises through the cap's plane: its loop is dropped, so
    // the cap covers its foot instead of leaving a hole around it.
    let covers = |x: f32, z: f32| {
        m.clip.indices.chunks_exact(3).any(|t| {
            let [a, b, c] = [t[0], t[1], t[2]]
                .map(|i| glam::Vec2::new(m.clip.vertices[i as usize].position[0], m.clip.vertices[i as usize].position[2]));
            let p = glam::Vec2::new(x, z);
            let s = [(a, b), (b, c), (c, a)].map(|(u, v)| (v - u).perp_dot(p - u));
            s.iter().all(|&d| d >= 0.0) || s.iter().all(|&d| d <= 0.0)
        })
    };
    assert!(covers(0.0, 0.0) && covers(-2.5, 0.9) && !covers(0.0, 1.3), "the cap covers the opening and no more");
    assert_eq!(m.clip_report.to_string(), format!("automatic cap at y = 0.90 m, 1 loop, {triangles} triangles"));
}

#[test]
fn the_clip_can_be_turned_off_or_read_from_a_file_in_model_units() {
    let off = load("open-hull.glb", &ModelOptions { clip: ClipOption::None, ..Default::default() });
    assert!(off.clip.indices.is_empty());
    assert_eq!(off.clip_report.to_string(), "none (asked for)");
    // The cap file is in the model's units (metres, 4 m long): it is placed as the model is.
    let path = models().join("open-hull-cap.obj");
    let file = load("open-hull.glb", &ModelOptions { clip: ClipOption::File(path.clone()), ..Default::default() });
    let (lo, hi) = file.clip.bounds().unwrap();
    assert!((lo.x + 3.0).abs() < 1e-4 && (hi.x - 3.0).abs() < 1e-4, "{lo} {hi}");
    assert!((lo.y - OPEN_HULL_RIM).abs() < 1e-4 && (hi.y - OPEN_HULL_RIM).abs() < 1e-4, "{lo} {hi}");
    assert!((hi.z - 1.2).abs() < 1e-3 && (lo.z + 1.2).abs() < 1e-3, "{lo} {hi}");
    assert!(file.clip.textures.is_empty() && file.clip.parts.is_empty());
    assert_eq!(file.clip_report, ClipReport::File { path: path.clone(), triangles: file.clip.triangle_count() });
    // Scaled and turned with the model: the same cap at twice the scale is twice as long.
    let scaled = load("open-hull.glb", &ModelOptions { clip: ClipOption::File(path), scale: Some(3.0), ..Default::default() });
    let (lo, hi) = scaled.clip.bounds().unwrap();
    assert!((hi.x - lo.x - 12.0).abs() < 1e-3, "{lo} {hi}");
}

#[test]
fn a_scene_file_names_the_clip_relative_to_itself() {
    let text = "[model]\npath = \"open-hull.glb\"\nclip = \"open-hull-cap.obj\"\n";
    let spec = water_ssr_assets::parse_scene_str(text, &models()).unwrap();
    let model = spec.model.unwrap();
    assert_eq!(model.clip, Some(ClipOption::File(models().join("open-hull-cap.obj"))));
    assert_eq!(model.options(Default::default()).clip, ClipOption::File(models().join("open-hull-cap.obj")));
    for (value, clip) in [("auto", ClipOption::Auto), ("none", ClipOption::None)] {
        let spec = water_ssr_assets::parse_scene_str(&format!("[model]\nclip = \"{value}\"\n"), &models()).unwrap();
        assert_eq!(spec.model.unwrap().clip, Some(clip));
    }
    let spec = water_ssr_assets::parse_scene_str("[model]\npath = \"open-hull.glb\"\n", &models()).unwrap();
    assert_eq!(spec.model.unwrap().options(Default::default()).clip, ClipOption::Auto, "automatic by default");
}

#[test]
fn the_checker_boat_keeps_its_texture_transform_wrap_modes_and_factor() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("models_checker");
    // KHR_texture_transform is required by the file, and accepted.
    let m = load_model(&checker::write_checker_boat(&dir, true), &ModelOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(m.warnings.is_empty(), "a used and supported extension is not `ignored`: {:?}", m.warnings);
    assert_eq!((m.stats.parts, m.stats.textures), (2, 1));
    let [texture] = m.mesh.textures.as_slice() else { panic!("one texture: {}", m.mesh.textures.len()) };
    assert_eq!(texture.wrap, [Wrap::Repeat, Wrap::Clamp], "the sampler's wrapS and wrapT");
    assert_eq!((texture.image.width(), texture.image.height()), (8, 8));
    // The sides' coordinates are scaled by the transform: u runs 0..2, v 0..1.
    let sides: Vec<&Vertex> = m.mesh.vertices.iter().filter(|v| v.color == checker::SIDE_FACTOR).collect();
    assert_eq!(sides.len(), 8, "two textured quads");
    let (u_max, v_max) = sides.iter().fold((0.0f32, 0.0f32), |(u, v), s| (u.max(s.uv[0]), v.max(s.uv[1])));
    assert_eq!((u_max, v_max), (2.0, 1.0));
    // Sides first, textured; the rest untextured with its factor.
    let draws = m.mesh.draws();
    assert_eq!(draws.iter().map(|d| d.texture).collect::<Vec<_>>(), [Some(0), None], "{draws:?}");
    assert_eq!(draws[0].indices, 0..12);
    assert!(m.mesh.vertices.iter().filter(|v| v.uv == [0.0; 2]).any(|v| v.color == checker::HULL_FACTOR));
    // The squares' centres: u' = 2u repeats, so u' = 0.25 and 1.25 are orange, 0.75 teal.
    for (u, want) in [(0.25, checker::ORANGE), (1.25, checker::ORANGE), (0.75, checker::TEAL), (1.75, checker::TEAL)] {
        let got = texture.sample(Vec2::new(u, 0.25));
        assert!((got - srgb(want)).abs().max_element() < 1e-6, "u' = {u}: {got} vs {}", srgb(want));
    }
    // Without the extension required (only used), the same model loads.
    let optional = load_model(&checker::write_checker_boat(&dir.join("optional"), false), &ModelOptions::default()).unwrap();
    assert_eq!(optional.mesh, m.mesh);
}
