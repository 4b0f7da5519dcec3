//! What reading a capture noticed that the user should know, as data: a test or a tool asks which warnings a file
//! earned without reading sentences. `Display` says what was found, in the file's and the library's terms only: which
//! option of a caller would change it is the caller's to add (the command line names its flags as it prints them).

use std::fmt;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::motion::feet::Side;
use crate::motion::units::{Units, UpAxis};

/// One thing odd about a capture that still gave its steps (or said why it gave none). Saved in a library with its
/// source, so a loaded library says what reading its files warned about.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Warning {
    /// The unit makes legs no person has.
    UnlikelyLegs {
        /// The unit read in.
        units: Units,
        /// Whether it was inferred rather than given.
        inferred: bool,
        /// The legs' length in it, m.
        leg_m: f32,
        /// A person's legs, m.
        typical_m: f32,
        /// The inferred unit, where it differs from the given one, and the legs' length in it, m.
        other: Option<(Units, f32)>,
    },
    /// No toe joint on one side: its contacts use the ankle alone.
    NoToe(Side),
    /// Read with the up axis given, the legs do not point down.
    LegsNotDown {
        /// The axis given.
        up: UpAxis,
        /// Pelvis to feet, in the file's axes as read.
        legs: Vec3,
    },
    /// Read as Z up, as the legs say.
    ReadAsZUp,
    /// The legs point neither down Y nor down Z: read as Y up.
    UpUnclear {
        /// Pelvis to feet.
        legs: Vec3,
    },
    /// The whole file is one piece of motion too short to keep.
    TooShort {
        /// The file's length, s.
        duration_s: f32,
        /// The shortest piece kept, s.
        min_s: f32,
    },
    /// Frames dropped where the pelvis jumps.
    DroppedFrames {
        /// How many.
        count: usize,
        /// The first one.
        first: usize,
    },
    /// No steps: neither foot lifts off.
    NoLiftOff,
    /// No steps: the feet lift off, but no lift-off makes a step.
    NoStep {
        /// Lift-offs.
        lifts: usize,
        /// Swings cut off by the start or end of a piece of motion.
        cut_off: usize,
        /// Swings with the other foot off the ground too.
        unsupported: usize,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Warning::UnlikelyLegs { units, inferred, leg_m, typical_m, other } => {
                let how = if *inferred { "inferred" } else { "given" };
                write!(
                    f,
                    "with the {how} unit {units} the legs are {leg_m:.2} m long, where a person's are about \
                     {typical_m} m"
                )?;
                if let Some((u, m)) = other {
                    write!(f, "; in {u} they are {m:.2} m")?;
                }
                write!(f, ": is the unit right?")
            }
            Warning::NoToe(side) => write!(f, "no {} toe joint found; contacts use the ankle alone", side.name()),
            Warning::LegsNotDown { up, legs } => write!(
                f,
                "read with {} up, as given, the legs point along ({:.2}, {:.2}, {:.2}) from the pelvis, not down: is \
                 the up axis right?",
                up.name().to_uppercase(),
                legs.x,
                legs.y,
                legs.z
            ),
            Warning::ReadAsZUp => write!(f, "read as Z up: its legs point along -Z"),
            Warning::UpUnclear { legs } => write!(
                f,
                "read as Y up, though its legs point along ({:.2}, {:.2}, {:.2}) from the pelvis, not clearly down Y \
                 or Z",
                legs.x, legs.y, legs.z
            ),
            Warning::TooShort { duration_s, min_s } => write!(
                f,
                "the file is {duration_s:.2} s long, shorter than the {min_s} s a piece of motion needs: no steps come \
                 from it"
            ),
            Warning::DroppedFrames { count, first } => {
                write!(f, "dropped {count} frame(s) where the pelvis jumps (first: frame {first})")
            }
            Warning::NoLiftOff => write!(f, "no steps: neither foot lifts off"),
            Warning::NoStep { lifts, cut_off, unsupported } => write!(
                f,
                "no steps: of its {lifts} lift-offs none is a step ({cut_off} cut off by the start or end, \
                 {unsupported} with the other foot off the ground too)"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One warning of each kind: the match fails to compile on a new one until it is listed here.
    fn one_of_each() -> Vec<Warning> {
        let legs = Vec3::new(0.0, -0.63, -0.63);
        let all = vec![
            Warning::UnlikelyLegs { units: Units::Mm, inferred: false, leg_m: 0.0866, typical_m: 0.95, other: None },
            Warning::UnlikelyLegs {
                units: Units::Mm,
                inferred: false,
                leg_m: 0.0866,
                typical_m: 0.95,
                other: Some((Units::Cm, 0.866)),
            },
            Warning::NoToe(Side::Left),
            Warning::LegsNotDown { up: UpAxis::Z, legs },
            Warning::ReadAsZUp,
            Warning::UpUnclear { legs },
            Warning::TooShort { duration_s: 0.1, min_s: 0.5 },
            Warning::DroppedFrames { count: 1, first: 0 },
            Warning::NoLiftOff,
            Warning::NoStep { lifts: 3, cut_off: 2, unsupported: 1 },
        ];
        for w in &all {
            match w {
                Warning::UnlikelyLegs { .. }
                | Warning::NoToe(_)
                | Warning::LegsNotDown { .. }
                | Warning::ReadAsZUp
                | Warning::UpUnclear { .. }
                | Warning::TooShort { .. }
                | Warning::DroppedFrames { .. }
                | Warning::NoLiftOff
                | Warning::NoStep { .. } => {}
            }
        }
        all
    }

    #[test]
    fn no_warning_names_a_command_line_flag() {
        // The library has no command line: a flag in its words would be wrong for the viewer and for a library
        // user, and the command line would name it twice once it adds its own hint.
        for w in one_of_each() {
            let words = w.to_string();
            assert!(!words.contains("--"), "{w:?} says '{words}'");
        }
    }

    #[test]
    fn a_wrong_unit_names_the_one_that_makes_a_person() {
        let legs = |other| {
            Warning::UnlikelyLegs { units: Units::Mm, inferred: false, leg_m: 0.0866, typical_m: 0.95, other }
                .to_string()
        };
        assert_eq!(
            legs(Some((Units::Cm, 0.866))),
            "with the given unit mm the legs are 0.09 m long, where a person's are about 0.95 m; in cm they are 0.87 \
             m: is the unit right?"
        );
        assert_eq!(
            legs(None),
            "with the given unit mm the legs are 0.09 m long, where a person's are about 0.95 m: is the unit right?"
        );
    }

    #[test]
    fn the_up_axis_and_the_missing_steps_say_what_was_found() {
        assert_eq!(
            Warning::LegsNotDown { up: UpAxis::Y, legs: Vec3::new(0.0, 0.1, -0.9) }.to_string(),
            "read with Y up, as given, the legs point along (0.00, 0.10, -0.90) from the pelvis, not down: is the up \
             axis right?"
        );
        assert_eq!(Warning::ReadAsZUp.to_string(), "read as Z up: its legs point along -Z");
        assert_eq!(
            Warning::UpUnclear { legs: Vec3::new(0.0, -0.63, -0.63) }.to_string(),
            "read as Y up, though its legs point along (0.00, -0.63, -0.63) from the pelvis, not clearly down Y or Z"
        );
        assert_eq!(
            Warning::TooShort { duration_s: 1.0 / 3.0, min_s: 0.5 }.to_string(),
            "the file is 0.33 s long, shorter than the 0.5 s a piece of motion needs: no steps come from it"
        );
        assert_eq!(Warning::NoLiftOff.to_string(), "no steps: neither foot lifts off");
        assert_eq!(
            Warning::NoStep { lifts: 3, cut_off: 2, unsupported: 1 }.to_string(),
            "no steps: of its 3 lift-offs none is a step (2 cut off by the start or end, 1 with the other foot off \
             the ground too)"
        );
    }
}
