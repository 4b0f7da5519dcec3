//! Every registered pass's shader (`shaders/common.wgsl` followed by its own file, as the renderer compiles it)
//! parses and validates with naga (no GPU needed), and the Rust mirrors of its structs have the sizes naga lays them
//! out with.
#![cfg(feature = "render")]

use footfall::render::pipelines::PASSES;

fn validate(name: &str, source: &str) -> (naga::Module, naga::valid::ModuleInfo) {
    let module =
        naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    (module, info)
}

fn modules() -> Vec<(&'static str, naga::Module)> {
    PASSES.iter().map(|p| (p.name, validate(p.name, p.wgsl).0)).collect()
}

#[test]
fn every_registered_shader_parses_and_validates_with_both_entry_points() {
    for (name, module) in &modules() {
        let entries: Vec<&str> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(entries, ["vs_main", "fs_main"], "{name}");
    }
}

#[test]
fn every_wgsl_file_is_common_or_a_registered_pass() {
    let dir = crate::common::root().join("shaders");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("shaders/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "wgsl"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    files.sort();
    let mut expected: Vec<String> =
        PASSES.iter().map(|p| p.name.to_owned()).chain(std::iter::once("common".to_owned())).collect();
    expected.sort();
    // A duplicate name would show here too, as a stem listed twice.
    assert_eq!(files, expected, "one WGSL file per registered pass, plus common.wgsl");
}

/// Size of the struct `name` in `module`, as naga lays it out for a uniform or storage buffer.
fn struct_size(module: &naga::Module, name: &str) -> Option<u32> {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).ok()?;
    module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).map(|(h, _)| layouter[h].size)
}

#[test]
fn rust_mirrors_match_the_shader_layouts() {
    use footfall::render::gpu_data::{CameraUniform, GroundUniform, MaterialUniform};
    let common = include_str!("../../shaders/common.wgsl");
    let (module, _) = validate("common.wgsl", common);
    assert_eq!(struct_size(&module, "Camera"), Some(size_of::<CameraUniform>() as u32), "Camera in common.wgsl");
    let modules = modules();
    for (name, module) in &modules {
        assert_eq!(struct_size(module, "Camera"), Some(size_of::<CameraUniform>() as u32), "Camera in {name}");
    }
    let find = |name: &str| &modules.iter().find(|(n, _)| *n == name).expect("registered pass").1;
    assert_eq!(struct_size(find("ground"), "Ground"), Some(size_of::<GroundUniform>() as u32));
    assert_eq!(struct_size(find("skinned"), "Material"), Some(size_of::<MaterialUniform>() as u32));
}
