//! Every `shaders/*.wgsl` parses and validates with naga (no GPU needed), and the Rust mirrors of its structs have
//! the sizes naga lays them out with.

use std::path::Path;

fn modules() -> Vec<(String, naga::Module, naga::valid::ModuleInfo)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("shaders/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "wgsl"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|file| {
            let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let source = std::fs::read_to_string(file).expect("readable");
            let module = naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
            let info =
                naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
                    .validate(&module)
                    .unwrap_or_else(|e| panic!("{name}: {e:?}"));
            (name, module, info)
        })
        .collect()
}

#[test]
fn every_shader_parses_and_validates_with_both_entry_points() {
    let modules = modules();
    let names: Vec<&str> = modules.iter().map(|(n, _, _)| n.as_str()).collect();
    assert_eq!(names, ["footprints.wgsl", "ground.wgsl", "lines.wgsl", "skinned.wgsl"], "one file per pipeline");
    for (name, module, _) in &modules {
        let entries: Vec<&str> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(entries, ["vs_main", "fs_main"], "{name}");
    }
}

#[cfg(feature = "render")]
/// Size of the struct `name` in `module`, as naga lays it out for a uniform or storage buffer.
fn struct_size(module: &naga::Module, name: &str) -> Option<u32> {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).ok()?;
    module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).map(|(h, _)| layouter[h].size)
}

#[cfg(feature = "render")]
#[test]
fn rust_mirrors_match_the_shader_layouts() {
    use footfall::render::gpu_data::{CameraUniform, GroundUniform, MaterialUniform};
    let modules = modules();
    let find = |file: &str| &modules.iter().find(|(n, _, _)| n == file).expect("shader").1;
    for file in ["footprints.wgsl", "ground.wgsl", "lines.wgsl", "skinned.wgsl"] {
        assert_eq!(struct_size(find(file), "Camera"), Some(size_of::<CameraUniform>() as u32), "Camera in {file}");
    }
    assert_eq!(struct_size(find("ground.wgsl"), "Ground"), Some(size_of::<GroundUniform>() as u32));
    assert_eq!(struct_size(find("skinned.wgsl"), "Material"), Some(size_of::<MaterialUniform>() as u32));
}
