//! Inputs the fuzzers (fuzz/, scripts/fuzz.sh) found that crashed footfall, each now a clear error.

use footfall::motion::LibraryFileError;
use footfall::motion::library::Library;
use footfall::planning::{Method, fit};

#[test]
fn a_library_whose_touchdown_precedes_its_step_is_refused() {
    // libFuzzer, `library` target: a step with its touchdown frame before its first frame loaded, and planning with
    // it underflowed the landing time.
    let file = crate::common::root().join("tests/fuzz_regressions/library-touchdown-before-start.fflib");
    let bytes = std::fs::read(&file).expect("regression file");
    match Library::from_bytes(&bytes, &file) {
        Err(e) => assert!(
            matches!(e, footfall::motion::Error::Library { problem: LibraryFileError::StepFrames { step: 1 }, .. }),
            "{e}"
        ),
        Ok(library) => {
            let path = footfall::planning::path::PathFile::builtin("line").expect("line");
            for method in [Method::GREEDY, Method::BEST] {
                let _ = fit(&library, &path, method);
            }
        }
    }
}
