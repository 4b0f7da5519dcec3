//! Length units of motion files, and inferring them from a skeleton's proportions.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// A length unit a capture may be written in (`--help` lists them with [`Units::about`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Units {
    /// Metres.
    M,
    /// Centimetres.
    Cm,
    /// Millimetres.
    Mm,
    /// Inches.
    In,
    /// The CMU database's unit: 1/0.45 inch (about 5.64 cm).
    Cmu,
}

/// Typical length from the pelvis joint to the ankle of an adult, metres (hip joint offset plus thigh and shin).
pub const TYPICAL_LEG_LENGTH_M: f32 = 0.95;

impl Units {
    /// Every unit, in the order inference considers them.
    pub const ALL: [Units; 5] = [Units::M, Units::Cm, Units::Mm, Units::In, Units::Cmu];

    /// Metres in one of this unit.
    pub fn metres(self) -> f32 {
        match self {
            Units::M => 1.0,
            Units::Cm => 0.01,
            Units::Mm => 0.001,
            Units::In => 0.0254,
            Units::Cmu => 0.0254 / 0.45,
        }
    }

    /// Short name, as the CLI takes it.
    pub fn name(self) -> &'static str {
        match self {
            Units::M => "m",
            Units::Cm => "cm",
            Units::Mm => "mm",
            Units::In => "in",
            Units::Cmu => "cmu",
        }
    }

    /// What it is, in a few words (the command line's help for it).
    pub fn about(self) -> &'static str {
        match self {
            Units::M => "Metres",
            Units::Cm => "Centimetres",
            Units::Mm => "Millimetres",
            Units::In => "Inches",
            Units::Cmu => "The CMU database's unit: 1/0.45 inch (about 5.64 cm)",
        }
    }

    /// The unit that makes `leg_length` (in file units) closest to a human leg, on a log scale so that a factor of
    /// two too long and too short weigh the same. `None` for a length that is not positive.
    pub fn infer_from_leg(leg_length: f32) -> Option<Units> {
        if !(leg_length.is_finite() && leg_length > 0.0) {
            return None;
        }
        let miss = |u: Units| (leg_length * u.metres() / TYPICAL_LEG_LENGTH_M).ln().abs();
        Self::ALL.into_iter().min_by(|a, b| miss(*a).total_cmp(&miss(*b)))
    }
}

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Units {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|u| u.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| format!("unknown unit '{s}', expected one of m, cm, mm, in, cmu"))
    }
}

/// A human pelvis-to-ankle length, m: anything outside this is a wrong unit (or not a person), not a tall or short
/// adult (0.75–1.15 m in the bundled captures, whose subjects span 1.5–1.9 m).
pub const HUMAN_LEG_LENGTH_M: (f32, f32) = (0.5, 1.5);

/// Which axis points up in the file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum UpAxis {
    /// Y up (BVH's usual convention and footfall's own).
    #[default]
    Y,
    /// Z up (some exporters); rotated to Y up on load.
    Z,
}

impl UpAxis {
    /// The up axis of a file whose legs point along `legs` (from the pelvis to the ankles, in the file's own axes,
    /// averaged over the motion): the one of −Y and −Z they point down along, clearly more than along the other.
    /// `None` where they point neither way (a capture lying down or upside down) or both about equally (sitting,
    /// crouching, a crawl), where only the file's maker knows.
    pub fn infer_from_legs(legs: glam::Vec3) -> Option<UpAxis> {
        let down = legs.normalize_or_zero();
        if down.y < -HALF_DOWN && down.y < down.z - CLEARLY {
            Some(UpAxis::Y)
        } else if down.z < -HALF_DOWN && down.z < down.y - CLEARLY {
            Some(UpAxis::Z)
        } else {
            None
        }
    }

    /// Short name, as the CLI takes it.
    pub fn name(self) -> &'static str {
        match self {
            UpAxis::Y => "y",
            UpAxis::Z => "z",
        }
    }

    /// What it is, in a few words (the command line's help for it).
    pub fn about(self) -> &'static str {
        match self {
            UpAxis::Y => "Y up (BVH's usual convention and footfall's own)",
            UpAxis::Z => "Z up (some exporters); rotated to Y up on load",
        }
    }
}

impl UpAxis {
    /// Both, Y first.
    pub const ALL: [UpAxis; 2] = [UpAxis::Y, UpAxis::Z];
}

/// How far down a leg must point, as the cosine of its angle from straight down: within 60°. A walking leg swings
/// about 30° either side of vertical.
const HALF_DOWN: f32 = 0.5;

/// How much more the legs must point down one axis than the other for that one to be up: a thigh held level (sitting)
/// points as much along the other axis as the shin does down.
const CLEARLY: f32 = 0.2;

impl FromStr for UpAxis {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "y" => Ok(UpAxis::Y),
            "z" => Ok(UpAxis::Z),
            _ => Err(format!("unknown up axis '{s}', expected y or z")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infers_bundled_units() {
        // Pelvis-to-ankle chains read off the bundled files' rest poses.
        assert_eq!(Units::infer_from_leg(107.0), Some(Units::Cm)); // CMU 07/03 on the CC_Base rig
        assert_eq!(Units::infer_from_leg(16.4), Some(Units::Cmu)); // CMU 131, original skeleton
        assert_eq!(Units::infer_from_leg(0.9), Some(Units::M));
        assert_eq!(Units::infer_from_leg(36.0), Some(Units::In));
        assert_eq!(Units::infer_from_leg(950.0), Some(Units::Mm));
        assert_eq!(Units::infer_from_leg(0.0), None);
        assert_eq!("CMU".parse::<Units>(), Ok(Units::Cmu));
        assert!("furlong".parse::<Units>().is_err());
    }

    #[test]
    fn the_up_axis_is_where_the_legs_point_away_from() {
        use glam::Vec3;
        assert_eq!(UpAxis::infer_from_legs(Vec3::new(0.1, -0.9, 0.2)), Some(UpAxis::Y));
        assert_eq!(UpAxis::infer_from_legs(Vec3::new(0.1, 0.2, -0.9)), Some(UpAxis::Z));
        // Upside down, lying along X, or no legs at all: no guess.
        assert_eq!(UpAxis::infer_from_legs(Vec3::new(0.0, 0.9, 0.0)), None);
        assert_eq!(UpAxis::infer_from_legs(Vec3::new(-0.9, 0.1, 0.1)), None);
        assert_eq!(UpAxis::infer_from_legs(Vec3::ZERO), None);
        // Sitting in either file: as far down one axis as along the other.
        assert_eq!(UpAxis::infer_from_legs(Vec3::new(0.0, -0.7, -0.7)), None);
    }

    #[test]
    fn every_unit_and_axis_parses_from_its_name_in_either_case() {
        for u in Units::ALL {
            assert_eq!(u.name().parse(), Ok(u));
            assert_eq!(u.name().to_uppercase().parse(), Ok(u));
            assert!(!u.about().is_empty());
        }
        for a in UpAxis::ALL {
            assert_eq!(a.name().parse(), Ok(a));
            assert_eq!(a.name().to_uppercase().parse(), Ok(a));
        }
        assert!("x".parse::<UpAxis>().is_err() && "km".parse::<Units>().is_err());
    }
}
