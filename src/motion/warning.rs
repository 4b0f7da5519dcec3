//! What reading a capture noticed that the user should know, as data: a test or a tool asks which warnings a file
//! earned without reading sentences. `Display` gives the words `extract` prints and its `--json` carries.

use std::fmt;

use glam::Vec3;
use serde::{Deserialize, Serialize, Serializer};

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
                    write!(f, "; --units {u} makes them {m:.2} m")?;
                }
                write!(f, ": is the unit right?")
            }
            Warning::NoToe(side) => write!(f, "no {} toe joint found; contacts use the ankle alone", side.name()),
            Warning::LegsNotDown { up, legs } => write!(
                f,
                "read with --up {} the legs point along ({:.2}, {:.2}, {:.2}) from the pelvis, not down: is the up \
                 axis right?",
                up.name(),
                legs.x,
                legs.y,
                legs.z
            ),
            Warning::ReadAsZUp => write!(f, "read as Z up: its legs point along -Z (--up y reads it as Y up)"),
            Warning::UpUnclear { legs } => write!(
                f,
                "read as Y up, though its legs point along ({:.2}, {:.2}, {:.2}) from the pelvis, not clearly down Y \
                 or Z: pass --up y or --up z to say which",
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
            Warning::NoLiftOff => {
                write!(f, "no steps: neither foot lifts off (both stay slower than --contact-speed throughout)")
            }
            Warning::NoStep { lifts, cut_off, unsupported } => write!(
                f,
                "no steps: of its {lifts} lift-offs none is a step ({cut_off} cut off by the start or end, \
                 {unsupported} with the other foot off the ground too)"
            ),
        }
    }
}

/// Serialises warnings as their words, for reports (`extract --json`); a library saves them as data.
pub fn serialize_as_words<S: Serializer>(warnings: &[Warning], serializer: S) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(warnings.iter().map(ToString::to_string))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrong_unit_names_the_one_that_makes_a_person() {
        let legs = |other| {
            Warning::UnlikelyLegs { units: Units::Mm, inferred: false, leg_m: 0.0866, typical_m: 0.95, other }
                .to_string()
        };
        assert_eq!(
            legs(Some((Units::Cm, 0.866))),
            "with the given unit mm the legs are 0.09 m long, where a person's are about 0.95 m; --units cm makes \
             them 0.87 m: is the unit right?"
        );
        assert!(legs(None).ends_with("about 0.95 m: is the unit right?"));
    }

    #[test]
    fn the_up_axis_and_the_missing_steps_read_as_before() {
        assert_eq!(
            Warning::LegsNotDown { up: UpAxis::Y, legs: Vec3::new(0.0, 0.1, -0.9) }.to_string(),
            "read with --up y the legs point along (0.00, 0.10, -0.90) from the pelvis, not down: is the up axis right?"
        );
        assert_eq!(
            Warning::TooShort { duration_s: 1.0 / 3.0, min_s: 0.5 }.to_string(),
            "the file is 0.33 s long, shorter than the 0.5 s a piece of motion needs: no steps come from it"
        );
        assert_eq!(
            Warning::NoStep { lifts: 3, cut_off: 2, unsupported: 1 }.to_string(),
            "no steps: of its 3 lift-offs none is a step (2 cut off by the start or end, 1 with the other foot off \
             the ground too)"
        );
    }

    #[test]
    fn reports_carry_the_words() {
        #[derive(Serialize)]
        struct Report {
            #[serde(serialize_with = "serialize_as_words")]
            warnings: Vec<Warning>,
        }
        let report = Report { warnings: vec![Warning::ReadAsZUp, Warning::DroppedFrames { count: 2, first: 7 }] };
        assert_eq!(
            serde_json::to_string(&report).expect("JSON"),
            r#"{"warnings":["read as Z up: its legs point along -Z (--up y reads it as Y up)","dropped 2 frame(s) where the pelvis jumps (first: frame 7)"]}"#
        );
    }
}
