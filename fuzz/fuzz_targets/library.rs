//! The saved library format: any bytes give a library or an error, and a library that loads can be planned with.
#![no_main]

use std::path::Path;

use footfall::planning::{Method, fit};
use footfall::motion::library::Library;
use footfall::planning::path::Path as WalkPath;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(library) = Library::from_bytes(data, Path::new("fuzz.fflib")) else { return };
    if library.steps.len() > 64 {
        return;
    }
    let Ok(path) = WalkPath::one_second_apart("fuzz", &[glam::Vec2::ZERO, glam::Vec2::X, glam::Vec2::new(1.0, 1.0)])
    else {
        return;
    };
    for method in [Method::GREEDY, Method::BEST] {
        let _ = fit(&library, &path, method);
    }
});
