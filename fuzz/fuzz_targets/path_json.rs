//! Path JSON: any text gives a path (which can be sampled) or an error.
#![no_main]

use std::path::Path;

use footfall::planning::path::PathFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(file) = PathFile::parse(text, Path::new("fuzz.json")) else { return };
    if let Ok(path) = file.to_path(Path::new("fuzz.json")) {
        let _ = path.sampled(30.0);
        let _ = path.at(path.start_s() + 0.5 * path.duration_s());
    }
});
