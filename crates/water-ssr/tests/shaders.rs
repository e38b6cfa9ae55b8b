//! Every WGSL file parses and validates with naga; no GPU needed.

use water_ssr::shaders;

fn validate(name: &str, source: &str) {
    let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
}

#[test]
fn every_pass_module_validates() {
    for (name, source) in shaders::all_modules() {
        validate(&name, &source);
    }
}

#[test]
fn shared_files_validate_on_their_own() {
    validate("common.wgsl", &(shaders::constants() + shaders::COMMON));
    // gerstner.wgsl reads the including module's `water` uniform.
    let water = "@group(0) @binding(0) var<uniform> water: Water;\n";
    validate("gerstner.wgsl", &(shaders::constants() + shaders::GERSTNER + water));
}

#[test]
fn every_wgsl_file_is_part_of_a_module() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let modules: Vec<String> = shaders::all_modules().into_iter().map(|(_, s)| s).collect();
    let mut dirs = vec![root];
    let mut files = 0;
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "wgsl") {
                let text = std::fs::read_to_string(&path).unwrap();
                assert!(modules.iter().any(|m| m.contains(&text)), "{} is in no validated module", path.display());
                files += 1;
            }
        }
    }
    assert!(files >= 12, "only {files} WGSL files found");
}

#[test]
fn each_trace_module_holds_exactly_its_own_method() {
    for method in water_ssr::TraceMethod::ALL {
        let source = shaders::ssr_trace_module(method, &water_ssr::Capabilities::FULL);
        assert_eq!(source.matches("fn trace_ray(").count(), 1, "{method}");
    }
    assert!(shaders::ssr_trace_module(water_ssr::TraceMethod::HiZ, &water_ssr::Capabilities::FULL).contains("hiz_finest_test"));
    assert!(shaders::ssr_trace_module(water_ssr::TraceMethod::Dda, &water_ssr::Capabilities::FULL).contains("dda_sample"));
}

#[test]
fn generated_constants_carry_the_rust_values() {
    let c = shaders::constants();
    assert!(c.contains(&format!("const MAX_WAVES: u32 = {}u;", water_ssr::MAX_WAVES)), "{c}");
    for (name, bit) in water_ssr::uniforms::ssr_flags::ALL {
        assert!(c.contains(&format!("const {name}: u32 = {bit}u;")), "{c}");
    }
}

/// Every entry point of every module that a device without compute or storage buffers
/// builds translates to GLSL ES 3.00 for WebGL2, as wgpu's GL backend translates it: no
/// storage buffer, no compute stage (naga refuses a storage buffer below ES 3.10).
#[test]
fn the_no_compute_modules_translate_to_webgl2_glsl() {
    let options =
        naga::back::glsl::Options { version: naga::back::glsl::Version::Embedded { version: 300, is_webgl: true }, ..Default::default() };
    let mut entry_points = 0;
    for (name, source) in shaders::no_compute_modules() {
        let module = naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
        assert!(!source.contains("var<storage"), "{name} declares a storage buffer");
        for entry in &module.entry_points {
            assert_ne!(entry.stage, naga::ShaderStage::Compute, "{name}: {}", entry.name);
            let pipeline =
                naga::back::glsl::PipelineOptions { shader_stage: entry.stage, entry_point: entry.name.clone(), multiview: None };
            // As wgpu does before any backend: the override constants take their defaults.
            let (module, info) =
                naga::back::pipeline_constants::process_overrides(&module, &info, Some((entry.stage, &entry.name)), &Default::default())
                    .unwrap_or_else(|e| panic!("{name}: {}: {e}", entry.name));
            let mut glsl = String::new();
            naga::back::glsl::Writer::new(&mut glsl, &module, &info, &options, &pipeline, Default::default())
                .and_then(|mut w| w.write())
                .unwrap_or_else(|e| panic!("{name}: {}: {e}", entry.name));
            assert!(glsl.starts_with("#version 300 es"), "{name}: {}", entry.name);
            entry_points += 1;
        }
    }
    // The boat's 3, the probe's, the sky's 2, the surface's 2, the shades' 2 x 2, the debug
    // view's 2, and linear's and dda's trace (3) and upsample (5) modules: at least 20.
    assert!(entry_points >= 20, "only {entry_points} entry points");
    // The storage variants are the ones with storage buffers.
    assert!(shaders::ssr_trace_module(water_ssr::TraceMethod::Dda, &water_ssr::Capabilities::FULL).contains("var<storage, read> pyramid"));
    assert!(shaders::debug_view_module(&water_ssr::Capabilities::FULL).contains("var<storage, read> pyramid"));
}
