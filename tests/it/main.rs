//! Every integration test in one binary (one link of wgpu, naga, egui and winit instead of one per file): a module
//! per area, `common` for shared helpers. Run one area with `cargo test --test it rigs::`.

mod common;
mod rig_corpus;

mod audit;
mod bad_characters;
mod bad_input;
mod builtin_paths;
mod characters;
mod fit_cli;
mod fit_real;
mod fit_synthetic;
mod follow;
mod framing;
mod fuzz_regressions;
mod gaits;
mod installed;
mod mirror;
mod no_panic;
mod planners;
mod properties;
mod real_data;
mod render;
mod render_cli;
mod replan;
mod resynth;
mod rigs;
mod roundtrip_bvh;
mod roundtrip_glb;
mod shaders;
mod viewer;
mod walk;
mod where_to_step;
