//! Every shader in `shaders/` parses and validates with naga on the CPU (as the GPU gets it).

use rotorsim::render::shaders::{COMMON, PASSES, full_source};

fn validate(name: &str, source: &str) {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{name}: {e:?}"));
}

#[test]
fn every_shader_file_is_used_and_validates() {
    validate("common.wgsl", COMMON);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.ends_with(".wgsl") || name == "common.wgsl" {
            continue;
        }
        files += 1;
        let source = full_source(&name)
            .unwrap_or_else(|| panic!("{name} is not listed in render::shaders::PASSES"));
        let on_disk = std::fs::read_to_string(&path).unwrap();
        assert!(
            source.ends_with(&on_disk),
            "{name}: bundled source differs from the file"
        );
        validate(&name, &source);
    }
    assert_eq!(files, PASSES.len());
}

#[test]
fn a_broken_shader_is_caught() {
    // The validator must be able to fail: an undefined identifier.
    let src = format!("{COMMON}\nfn f() -> f32 {{ return undefined_thing; }}");
    assert!(naga::front::wgsl::parse_str(&src).is_err());
}
