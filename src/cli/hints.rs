//! What the user can do about an error or a capture's warning, in the command line's words. The library's errors
//! and warnings say what is wrong (the file, the line, the names, what the legs do); only the command line knows its
//! flags, so it adds which one to use as it prints them.

use footfall::motion::feet::FeetError;
use footfall::motion::{LibraryFileError, Warning};
use footfall::planning::PlanError;
use footfall::walk::retarget::RetargetError;

/// How to rebuild a library footfall cannot read.
const REBUILD: &str = "rebuild it with `footfall extract --out`";

/// The hint to print after `e`'s message (its own separator first), where one of its layers' errors has one.
pub fn hint(e: &anyhow::Error) -> Option<String> {
    // Each layer's error may arrive on its own or inside the crate's, as `is_bad_input` finds them.
    if let Some(e) = e.downcast_ref::<footfall::Error>() {
        return of_crate(e);
    }
    if let Some(e) = e.downcast_ref::<footfall::motion::Error>() {
        return motion_hint(e);
    }
    if let Some(e) = e.downcast_ref::<footfall::planning::Error>() {
        return of_planning(e);
    }
    if let Some(e) = e.downcast_ref::<footfall::walk::Error>() {
        return of_walk(e);
    }
    None
}

fn of_crate(e: &footfall::Error) -> Option<String> {
    match e {
        footfall::Error::Motion(e) => motion_hint(e),
        footfall::Error::Planning(e) => of_planning(e),
        footfall::Error::Walk(e) => of_walk(e),
        _ => None,
    }
}

/// The hint for a capture or library that cannot be read (a file `--skip-bad` passed over gets it too).
pub fn motion_hint(e: &footfall::motion::Error) -> Option<String> {
    use footfall::motion::Error;
    match e {
        Error::Feet { problem: FeetError::NotFound { side, .. }, .. } => Some(format!("; name it with --{side}-foot")),
        Error::UnknownUnits { .. } => Some("; pass --units".into()),
        Error::Library { problem: LibraryFileError::NotALibrary, .. } => {
            Some(" (expected a file written by `footfall extract --out`)".into())
        }
        Error::Library { problem: LibraryFileError::Version { .. }, .. } => Some(format!(": {REBUILD}")),
        Error::Library { problem: LibraryFileError::Corrupt(_), .. } => Some(format!("; {REBUILD}")),
        _ => None,
    }
}

/// The hint to print after what reading a capture warned about (its own separator first), where a flag changes it.
pub fn warning_hint(w: &Warning) -> Option<String> {
    match w {
        Warning::UnlikelyLegs { other: Some((units, _)), .. } => Some(format!(" (pass --units {units})")),
        // Only an axis given warns so; left out, the legs choose it (or say they cannot).
        Warning::LegsNotDown { .. } => Some(" (leave out --up to infer it from the legs)".into()),
        Warning::ReadAsZUp => Some(" (--up y reads it as Y up)".into()),
        Warning::UpUnclear { .. } => Some(": pass --up y or --up z to say which".into()),
        Warning::NoLiftOff => Some(" (both stay slower than --contact-speed throughout)".into()),
        // Listed rather than `_`, so a new warning is a decision here, not silently without a hint.
        Warning::UnlikelyLegs { other: None, .. }
        | Warning::NoToe(_)
        | Warning::TooShort { .. }
        | Warning::DroppedFrames { .. }
        | Warning::NoStep { .. } => None,
    }
}

/// A capture's warning as the command line prints it: the library's words and the hint.
pub fn warning_words(w: &Warning) -> String {
    format!("{w}{}", warning_hint(w).unwrap_or_default())
}

fn of_planning(e: &footfall::planning::Error) -> Option<String> {
    use footfall::planning::Error;
    match e {
        Error::Plan(PlanError::EmptyLibrary) => Some(" (check the files and --contact-speed)".into()),
        Error::Motion(e) => motion_hint(e),
        _ => None,
    }
}

fn of_walk(e: &footfall::walk::Error) -> Option<String> {
    use footfall::walk::Error;
    match e {
        Error::Retarget(e) | Error::CaptureRetarget { source: e, .. } => of_retarget(e),
        Error::Planning(e) => of_planning(e),
        Error::Motion(e) => motion_hint(e),
        _ => None,
    }
}

fn of_retarget(e: &RetargetError) -> Option<String> {
    const BONE_MAP: &str = "give a bone map with --bone-map";
    Some(match e {
        RetargetError::NoLegs { .. } | RetargetError::Undriven { .. } => format!("; {BONE_MAP}"),
        RetargetError::FootOffChain { .. } => format!("; {BONE_MAP} whose feet are in the legs' chains"),
        RetargetError::NeverPlanted { walked_mps: Some(_), .. } => return None,
        RetargetError::NeverPlanted { .. } => {
            format!("; check which joints drive it with walk --print-bone-map, or {BONE_MAP}")
        }
        RetargetError::FeetStill { .. } => {
            format!("; check which joints drive the feet with walk --print-bone-map, or {BONE_MAP}")
        }
        RetargetError::NotPersonSized { .. } => return None,
    })
}
