//! Scene files: the printed default round-trips exactly and is complete, every key is
//! honoured, missing keys keep the built-in values, and the example scenes load.

use std::path::{Path, PathBuf};

use water_ssr::{Camera, Scene, SsrSettings, Wave};
use water_ssr_assets::{default_scene_toml, load_model, load_scene_file, parse_scene_str, Limits, SceneSpec, UpAxis};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn parse(text: &str) -> SceneSpec {
    parse_scene_str(text, Path::new("/scenes")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn printed_default_loads_as_the_built_in_settings() {
    let spec = parse(&default_scene_toml());
    assert_eq!(spec, SceneSpec::default());
    assert_eq!(spec.camera, Camera::default());
    assert_eq!(spec.ssr, SsrSettings::default());
    let d = Scene::default();
    assert_eq!((&spec.scene.water, &spec.scene.sun, &spec.scene.sky, spec.scene.material), (&d.water, &d.sun, &d.sky, d.material));
}

/// Field names at the top level of a `Debug` rendering `Name { a: .., b: Inner { .. } }`.
fn debug_fields(debug: &str) -> Vec<String> {
    let body = &debug[debug.find('{').unwrap() + 1..debug.rfind('}').unwrap()];
    let (mut depth, mut fields, mut start) = (0, Vec::new(), 0);
    for (i, c) in body.char_indices() {
        match c {
            '{' | '[' | '(' => depth += 1,
            '}' | ']' | ')' => depth -= 1,
            ':' if depth == 0 => fields.push(body[start..i].trim().to_owned()),
            ',' if depth == 0 => start = i + 1,
            _ => {}
        }
    }
    fields
}

#[test]
fn printed_default_states_every_settings_field() {
    let printed: toml::Table = toml::from_str(&default_scene_toml()).unwrap();
    let d = Scene::default();
    let tables = [
        ("sun", format!("{:?}", d.sun)),
        ("sky", format!("{:?}", d.sky)),
        ("water", format!("{:?}", d.water)),
        ("boat", format!("{:?}", d.material)),
        ("camera", format!("{:?}", Camera::default())),
        ("ssr", format!("{:?}", SsrSettings::default())),
    ];
    for (name, debug) in tables {
        let table = printed[name].as_table().unwrap_or_else(|| panic!("[{name}] missing"));
        for field in debug_fields(&debug) {
            assert!(table.contains_key(&field), "[{name}] does not print `{field}`");
        }
    }
    let waves = printed["water"]["waves"].as_array().unwrap();
    assert_eq!(waves.len(), d.water.waves.len());
    for field in debug_fields(&format!("{:?}", d.water.waves[0])) {
        assert!(waves.iter().all(|w| w.as_table().unwrap().contains_key(&field)), "waves do not print `{field}`");
    }
}

/// Changes the value on one `key = value` line: numbers roughly halved, booleans flipped.
fn perturb(line: &str) -> String {
    let (key, rest) = line.split_once(" = ").unwrap();
    let value = rest.split(" #").next().unwrap().trim();
    let num = |s: &str| -> String {
        match s.trim().parse::<i64>() {
            // Halved, or raised where halving would leave the range (a stride of 1).
            Ok(i) if i > 1 => (i / 2).to_string(),
            Ok(i) => (i + 1).to_string(),
            Err(_) => format!("{}", s.trim().parse::<f64>().unwrap() * 0.5 + 0.001),
        }
    };
    let new = match value {
        "true" => "false".to_owned(),
        "false" => "true".to_owned(),
        // The string keys: another value of the same key.
        v if v.starts_with('"') => match v.trim_matches('"') {
            "linear" => "\"dda\"".to_owned(),
            "projected" => "\"fixed\"".to_owned(),
            "fixed" => "\"projected\"".to_owned(),
            "full" => "\"half\"".to_owned(),
            "half" => "\"full\"".to_owned(),
            "none" => "\"planar\"".to_owned(),
            "ray" => "\"offset\"".to_owned(),
            _ => "\"linear\"".to_owned(),
        },
        v if v.starts_with('[') => format!("[{}]", v.trim_matches(['[', ']']).split(',').map(num).collect::<Vec<_>>().join(", ")),
        v => num(v),
    };
    format!("{key} = {new}")
}

#[test]
fn every_printed_key_is_honoured() {
    let text = default_scene_toml();
    let default = SceneSpec::default();
    let mut checked = 0;
    for (i, line) in text.lines().enumerate() {
        if line.starts_with('#') || !line.contains(" = ") {
            continue;
        }
        let changed: Vec<String> = text.lines().enumerate().map(|(j, l)| if i == j { perturb(l) } else { l.to_owned() }).collect();
        let spec = parse(&changed.join("\n"));
        assert_ne!(spec, default, "changing `{line}` to `{}` changed nothing", perturb(line));
        checked += 1;
    }
    assert!(checked > 50, "only {checked} keys");
}

#[test]
fn an_empty_file_is_the_built_in_scene() {
    assert_eq!(parse(""), SceneSpec::default());
    assert_eq!(parse("# just a comment\n[sun]\n[water]\n"), SceneSpec::default());
}

#[test]
fn missing_keys_keep_the_built_in_values() {
    let spec = parse("[sun]\nelevation_deg = 10\n\n[camera]\nfov_y_deg = 30\n\n[ssr]\nenabled = false\n");
    let mut expected = SceneSpec::default();
    expected.scene.sun.elevation_deg = 10.0;
    expected.camera.fov_y_deg = 30.0;
    expected.ssr.enabled = false;
    assert_eq!(spec, expected);
    // Integers are accepted where numbers are expected.
    assert_eq!(parse("[sun]\nintensity = 2\n").scene.sun.intensity, 2.0);
}

#[test]
fn waves_take_missing_fields_from_the_built_in_wave_at_their_position() {
    let builtin = water_ssr::WaterSettings::default().waves;
    let text = "[[water.waves]]\namplitude = 0.3\n\n[[water.waves]]\nwavelength = 20.0\n\n[[water.waves]]\n[[water.waves]]\n[[water.waves]]\nspeed = 1.5\n";
    let waves = parse(text).scene.water.waves;
    assert_eq!(waves.len(), 5);
    assert_eq!(waves[0], Wave { amplitude: 0.3, ..builtin[0] });
    // A new wavelength without a speed gets the deep-water speed of that wavelength.
    assert_eq!(waves[1], Wave { wavelength: 20.0, speed: Wave::deep_water(0.0, 20.0, 0.0, 0.0).speed, ..builtin[1] });
    assert_eq!(waves[2], builtin[2]);
    assert_eq!(waves[3], builtin[3]);
    // Past the end of the built-in list, the last built-in wave is the default.
    assert_eq!(waves[4], Wave { speed: 1.5, ..builtin[3] });
    // An empty list is flat water.
    assert!(parse("[water]\nwaves = []\n").scene.water.is_flat());
}

#[test]
fn the_model_table_is_relative_to_the_scene_file() {
    let spec = parse("[model]\npath = \"boats/skiff.glb\"\nscale = 0.5\nup = \"z\"\ndraft = 0.25\n");
    let m = spec.model.unwrap();
    assert_eq!(m.path.as_deref(), Some(Path::new("/scenes/boats/skiff.glb")));
    assert_eq!((m.scale, m.up, m.draft), (Some(0.5), Some(UpAxis::Z), Some(0.25)));
    assert_eq!(parse("[model]\nscale = 2\n").model.unwrap().path, None);
    assert_eq!(parse("").model, None);
}

#[test]
fn example_scenes_load_with_their_models() {
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let spec = load_scene_file(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_ne!(spec, SceneSpec::default(), "{} changes nothing", path.display());
        if let Some(model) = &spec.model {
            let path = model.path.as_ref().expect("example models name a file");
            load_model(path, &model.options(Limits::default())).unwrap_or_else(|e| panic!("{e}"));
        }
        n += 1;
    }
    assert!(n >= 4, "only {n} example scenes");
}
