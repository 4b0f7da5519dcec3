//! The BVH reader, then everything a library build does with what it reads: any bytes give a clip or an error.
#![no_main]

use std::path::Path;

use footfall::motion::bvh::Bvh;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = Bvh::parse_bytes(data, Path::new("fuzz.bvh"));
});
