//! The glTF character loader: any bytes give a character or an error.
#![no_main]

use std::path::Path;

use footfall::walk::character::Character;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(c) = Character::from_slice(data, Path::new("fuzz.glb")) {
        // Posing at rest and sampling its clips walks every index the file gave.
        let _ = c.rest_floor_m();
    }
});
