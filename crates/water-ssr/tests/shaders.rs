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
        validate(name, &source);
    }
}

#[test]
fn shared_files_validate_on_their_own() {
    validate("common.wgsl", shaders::COMMON);
    validate("gerstner.wgsl", shaders::GERSTNER);
}

#[test]
fn every_wgsl_file_is_part_of_a_module() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let modules: Vec<String> = shaders::all_modules().into_iter().map(|(_, s)| s).collect();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "wgsl") {
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(modules.iter().any(|m| m.contains(&text)), "{} is in no validated module", path.display());
        }
    }
}
