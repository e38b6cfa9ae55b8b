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
        let source = shaders::ssr_trace_module(method);
        assert_eq!(source.matches("fn trace_ray(").count(), 1, "{method}");
    }
    assert!(shaders::ssr_trace_module(water_ssr::TraceMethod::HiZ).contains("hiz_finest_test"));
    assert!(shaders::ssr_trace_module(water_ssr::TraceMethod::Dda).contains("dda_sample"));
}

#[test]
fn generated_constants_carry_the_rust_values() {
    let c = shaders::constants();
    assert!(c.contains(&format!("const MAX_WAVES: u32 = {}u;", water_ssr::MAX_WAVES)), "{c}");
    for (name, bit) in water_ssr::uniforms::ssr_flags::ALL {
        assert!(c.contains(&format!("const {name}: u32 = {bit}u;")), "{c}");
    }
}
