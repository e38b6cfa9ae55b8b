//! OBJ materials and textures as users meet them: a broken MTL file, a missing texture and a
//! texture that is neither PNG nor JPEG are warnings naming the file (the geometry still
//! loads, the material's colour without the texture), and a JPEG texture decodes and is
//! sampled like a PNG one. The files are written per test into Cargo's scratch folder; the images are
//! encoded here with the `image` crate, so no binary test data is checked in.

use std::path::{Path, PathBuf};

use water_ssr_assets::{load_model, LoadedModel, ModelOptions};

/// A folder of its own for each test.
fn folder(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("obj_materials").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 2 m x 1 m quad (two triangles) whose texture coordinates cover the middle of the
/// image, using material `paint` of `mtl` (no `mtllib` line when `None`).
fn write_obj(dir: &Path, mtl: Option<&str>) -> PathBuf {
    let mut text = String::new();
    if let Some(m) = mtl {
        text += &format!("mtllib {m}\n");
    }
    text += "v -1 0 -0.5\nv 1 0 -0.5\nv 1 0 0.5\nv -1 0 0.5\nv 0 0.8 0\n";
    text += "vt 0.25 0.25\nvt 0.75 0.25\nvt 0.75 0.75\nvt 0.25 0.75\nvt 0.5 0.5\n";
    text += "usemtl paint\nf 1/1 2/2 5/5\nf 2/2 3/3 5/5\nf 3/3 4/4 5/5\nf 4/4 1/1 5/5\n";
    let path = dir.join("boat.obj");
    std::fs::write(&path, text).unwrap();
    path
}

fn write_mtl(dir: &Path, body: &str) {
    std::fs::write(dir.join("paint.mtl"), body).unwrap();
}

fn load(path: &Path) -> LoadedModel {
    load_model(path, &ModelOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn colors(model: &LoadedModel) -> Vec<[f32; 3]> {
    model.mesh.vertices.iter().map(|v| v.color).collect()
}

/// The albedo the renderer draws at each vertex: its colour times the texture of its part at
/// its coordinate (the model is one object, so one part).
fn albedos(model: &LoadedModel) -> Vec<[f32; 3]> {
    let [texture] = model.mesh.textures.as_slice() else { panic!("one texture expected, got {}", model.mesh.textures.len()) };
    model.mesh.vertices.iter().map(|v| (glam::Vec3::from(v.color) * texture.sample(glam::Vec2::from(v.uv))).to_array()).collect()
}

/// The model loaded with exactly one warning, which contains every one of `parts` (the
/// file it is about and what happens, in the project's words).
fn assert_one_warning_saying(model: &LoadedModel, parts: &[&str]) {
    assert_eq!(model.warnings.len(), 1, "{:?}", model.warnings);
    let w = &model.warnings[0];
    for part in parts {
        assert!(w.contains(part), "the warning should say `{part}`: {w}");
    }
}

/// The linear value of sRGB byte `s`.
fn linear(s: u8) -> f32 {
    let c = f32::from(s) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A uniform 16 x 16 image of `rgb`, encoded as PNG or JPEG.
fn encoded(rgb: [u8; 3], format: image::ImageFormat) -> Vec<u8> {
    let img = image::RgbImage::from_pixel(16, 16, image::Rgb(rgb));
    let mut bytes = std::io::Cursor::new(Vec::new());
    img.write_to(&mut bytes, format).unwrap();
    bytes.into_inner()
}

#[test]
fn a_broken_mtl_is_a_warning_and_the_model_is_drawn_without_materials() {
    let dir = folder("bad_mtl");
    // A valid MTL first, so that the broken one is seen to change something.
    write_mtl(&dir, "newmtl paint\nKd 0.2 0.4 0.6\n");
    let good = load(&write_obj(&dir, Some("paint.mtl")));
    assert!(good.warnings.is_empty(), "{:?}", good.warnings);
    assert!(colors(&good).iter().all(|c| *c == [0.2, 0.4, 0.6]), "the MTL's Kd is used: {:?}", colors(&good));

    write_mtl(&dir, "newmtl paint\nKd red green blue\n");
    let broken = load(&write_obj(&dir, Some("paint.mtl")));
    let mtl = dir.join("paint.mtl");
    assert_one_warning_saying(
        &broken,
        &[&format!("the material file {} is not valid MTL", mtl.display()), "the model is drawn without its materials"],
    );
    assert_eq!(broken.stats.triangles, 4, "the geometry still loads");
    let plain = load(&write_obj(&folder("no_mtl"), None));
    assert_eq!(colors(&broken), colors(&plain), "drawn as if it had no material file");
}

#[test]
fn a_missing_texture_is_a_warning_and_the_material_colour_is_kept() {
    let dir = folder("missing_texture");
    write_mtl(&dir, "newmtl paint\nKd 0.2 0.4 0.6\nmap_Kd no-such-image.png\n");
    let model = load(&write_obj(&dir, Some("paint.mtl")));
    let texture = dir.join("no-such-image.png");
    assert_one_warning_saying(
        &model,
        &[&format!("the texture {} of material `paint` does not exist", texture.display()), "the material's colour is used without it"],
    );
    assert_eq!(model.stats.textures, 0);
    assert!(model.mesh.textures.is_empty() && model.mesh.parts.is_empty(), "drawn untextured");
    assert!(colors(&model).iter().all(|c| *c == [0.2, 0.4, 0.6]), "Kd without the texture: {:?}", colors(&model));
}

#[test]
fn a_texture_that_is_neither_png_nor_jpeg_is_a_warning_naming_it() {
    // Plain text, and a real image format the loader does not read (BMP): both warned about,
    // naming the texture and its material, and the material's colour drawn without it.
    // A 2 x 2, 24-bit BMP written by hand (the loader has no BMP decoder, and enabling one
    // in the `image` crate for the test would give the loader one too).
    let mut bmp = Vec::new();
    bmp.extend_from_slice(b"BM");
    for v in [70u32, 0, 54, 40, 2, 2] {
        bmp.extend_from_slice(&v.to_le_bytes());
    }
    bmp.extend_from_slice(&1u16.to_le_bytes());
    bmp.extend_from_slice(&24u16.to_le_bytes());
    for v in [0u32, 16, 2835, 2835, 0, 0] {
        bmp.extend_from_slice(&v.to_le_bytes());
    }
    for _ in 0..2 {
        bmp.extend_from_slice(&[30, 20, 10, 30, 20, 10, 0, 0]);
    }
    assert_eq!(bmp.len(), 70);
    for (name, bytes) in [("text", b"this is not an image\n".to_vec()), ("bmp", bmp)] {
        let dir = folder(&format!("not_an_image_{name}"));
        std::fs::write(dir.join("paint.png"), &bytes).unwrap();
        write_mtl(&dir, "newmtl paint\nKd 1 1 1\nmap_Kd paint.png\n");
        let model = load(&write_obj(&dir, Some("paint.mtl")));
        let what = format!("the texture {} of material `paint`: ", dir.join("paint.png").display());
        assert_one_warning_saying(&model, &[&what, "; the material's colour is used without it"]);
        if name == "text" {
            // No image signature at all: the project's own sentence says so.
            assert_one_warning_saying(&model, &[&format!("{what}is not a PNG or JPEG image;")]);
        }
        assert_eq!(model.stats.textures, 0, "{name}");
        assert!(model.mesh.textures.is_empty() && model.mesh.parts.is_empty(), "{name}: drawn untextured");
        assert!(colors(&model).iter().all(|c| *c == [1.0; 3]), "{name}: Kd alone");
    }
}

#[test]
fn a_jpeg_texture_decodes_and_is_sampled_like_a_png() {
    let rgb = [200, 120, 40];
    let mut baked = Vec::new();
    for (name, format) in [("paint.jpg", image::ImageFormat::Jpeg), ("paint.png", image::ImageFormat::Png)] {
        let dir = folder(&format!("texture_{}", name.replace('.', "_")));
        std::fs::write(dir.join(name), encoded(rgb, format)).unwrap();
        write_mtl(&dir, &format!("newmtl paint\nKd 1 1 1\nmap_Kd {name}\n"));
        let model = load(&write_obj(&dir, Some("paint.mtl")));
        assert!(model.warnings.is_empty(), "{name}: {:?}", model.warnings);
        assert_eq!(model.stats.textures, 1, "{name}: one texture decoded");
        assert!(colors(&model).iter().all(|c| *c == [1.0; 3]), "{name}: Kd, not baked");
        baked.push(albedos(&model));
    }
    // PNG is lossless: exactly the texture's colour (Kd 1). JPEG of a uniform image comes
    // back within a couple of sRGB levels: within the linear step of 3 levels at each channel.
    let want = rgb.map(linear);
    for c in &baked[1] {
        assert!((0..3).all(|k| (c[k] - want[k]).abs() < 1e-6), "PNG texel {c:?} vs {want:?}");
    }
    for c in &baked[0] {
        for k in 0..3 {
            let step = linear(rgb[k].saturating_add(3)) - want[k];
            assert!((c[k] - want[k]).abs() <= step, "JPEG texel {c:?} vs {want:?} (channel {k})");
        }
    }
}
