//! What a plan falls short of, as data: each warning names the stretch, region, stone or stance it concerns and
//! why, so a test or a tool can ask which warnings a plan earned without reading sentences. `Display` gives the
//! words the command line prints and `--json` carries (serialised as those words, so the output is the same as when
//! the warnings were strings).

use std::fmt;

use glam::Vec2;
use serde::{Serialize, Serializer};

use crate::motion::feet::Side;
use crate::planning::path::Region;

/// The library's longest step and how far adapting may stretch a step: what a gap or a region is measured against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stride {
    /// Longest captured step (support ankle to landing), m.
    pub longest_m: f32,
    /// Most a step's length is scaled by adapting it.
    pub stretch: f32,
}

impl Stride {
    /// The longest step stretched as far as adapting goes, m.
    pub fn stretched_m(self) -> f32 {
        self.longest_m * self.stretch
    }

    /// How much longer stretching makes a step, percent.
    pub fn stretch_percent(self) -> f32 {
        100.0 * (self.stretch - 1.0)
    }
}

/// Where the path itself runs over a region: first and last time, and how far along the path that is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// First time the path is inside the region, s.
    pub from_s: f32,
    /// Last time, s.
    pub to_s: f32,
    /// Path length between the two, m.
    pub across_m: f32,
}

/// Why a stretch of the walk falls behind its path.
#[derive(Clone, Debug, PartialEq)]
pub enum LagCause {
    /// A keep-out region covers the path there and no step fits over or beside it.
    KeepOut {
        /// The region's index among the path's keep-out regions.
        index: usize,
        /// The region.
        region: Region,
        /// Where the path crosses it.
        crossing: Crossing,
        /// What the library's steps reach.
        stride: Stride,
    },
    /// The path is faster than the library's fast steps.
    TooFast {
        /// The path's speed over the stretch, m/s.
        path_mps: f32,
        /// The library's fast steps' speed, m/s.
        library_mps: f32,
        /// Whether that is its running steps' (where the path runs), not all its steps'.
        running: bool,
    },
    /// The path turns faster than the library's sharp steps.
    TooSharp {
        /// The path's turn rate over the stretch, rad/s.
        path_rad_s: f32,
        /// The library's sharp steps' turn rate, rad/s.
        library_rad_s: f32,
    },
    /// The library could follow the stretch but the chosen steps drifted off it.
    Drifted {
        /// The library's fast steps' speed, m/s.
        library_mps: f32,
        /// The library's sharp steps' turn rate, rad/s.
        library_rad_s: f32,
    },
}

/// Why a stone has no footprint near it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StoneCause {
    /// It is further from the stone before it than the library's longest step, stretched.
    TooFar {
        /// Distance from the stone before, m.
        gap_m: f32,
        /// The library's reach.
        stride: Stride,
    },
    /// It is nearer the stone before it than the library's shortest step, shrunk.
    TooNear {
        /// Distance from the stone before, m.
        gap_m: f32,
        /// The library's shortest step, m.
        shortest_m: f32,
    },
    /// The plan has no footprint of the foot the stone names (`None`: of any foot).
    NoFootprint(Option<Side>),
    /// The steps that fit the path around it could not be adapted onto it.
    NotAdapted,
}

/// Why a foot ends away from its mark in the goal stance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GoalCause {
    /// The plan ends well before the path does.
    EndsEarly,
    /// Few of the library's resting steps land as wide as the stance.
    Width {
        /// The stance's width, m.
        width_m: f32,
        /// Resting steps that land within 20% of that width.
        fitting: usize,
        /// Resting steps in the library.
        resting: usize,
    },
}

/// Why the walk does not begin from its start stance.
#[derive(Clone, Debug, PartialEq)]
pub enum StartCause {
    /// The planner (named) does not plan from a start stance.
    Planner(String),
    /// No start step that fits the path begins with its feet as the stance has them.
    NoStartStep,
}

/// Why the body does not face the way the path asks, on average.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FacingCause {
    /// The path asks to walk at an angle to the body that no step of the library walks at.
    NoStepWalksSo {
        /// The angle asked where it is asked most, rad.
        asked_rad: f32,
        /// When that is, s.
        at_s: f32,
        /// How far the library's nearest step's direction is from it, rad.
        nearest_rad: f32,
    },
    /// The library has such steps but the plan did not keep to them.
    NotKept {
        /// The angle asked where it is asked most, rad.
        asked_rad: f32,
    },
}

/// How far a plan's cadence may be from the one its path asks before it is warned about (a tenth).
pub const CADENCE_WARNING: f32 = 0.1;

/// One way a plan falls short of its path.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// A stretch where the walk is further than [`crate::planning::metrics::LAG_WARNING_M`] from the path.
    Lag {
        /// First time it is, s.
        from_s: f32,
        /// Last time, s.
        to_s: f32,
        /// Largest distance, m.
        worst_m: f32,
        /// Why.
        cause: LagCause,
    },
    /// Walking steps where the path runs past the pace anyone walks ([`crate::planning::gait`]).
    WalksWhereItRuns {
        /// First time, s.
        from_s: f32,
        /// Last time, s.
        to_s: f32,
        /// The path's fastest pace there, m/s.
        pace_mps: f32,
        /// The fastest walking step planned there, m/s.
        walked_mps: f32,
        /// The pace past which no one walks, m/s.
        limit_mps: f32,
        /// Whether the library has running steps (none was taken there), or none at all.
        library_runs: bool,
    },
    /// The walk stops at the end of the path while running, and no running step of the library comes to rest: it
    /// stops mid-stride.
    EndsRunning {
        /// The pace of the path's last second, m/s.
        pace_mps: f32,
    },
    /// The path asks a cadence the plan's steps keep off by more than [`CADENCE_WARNING`].
    CadenceMissed {
        /// The cadence asked, steps a minute.
        asked_spm: f32,
        /// The plan's, steps a minute (its steps over their time).
        planned_spm: f32,
    },
    /// Footprints that touch a keep-out region.
    KeepOut {
        /// The region's index among the path's keep-out regions.
        index: usize,
        /// The region.
        region: Region,
        /// When each footprint touching it lands, s.
        times_s: Vec<f32>,
        /// How deep the deepest goes into it, m.
        deepest_m: f32,
        /// Where the path itself crosses it; `None` where it is off the path.
        crossing: Option<Crossing>,
        /// What the library's steps reach.
        stride: Stride,
    },
    /// A stone with no footprint within [`crate::planning::metrics::STONE_WARNING_M`].
    Stone {
        /// Its index among the path's stones.
        index: usize,
        /// Where it is.
        at: Vec2,
        /// How far the nearest footprint is, m (infinite where there is none).
        miss_m: f32,
        /// Why.
        cause: StoneCause,
    },
    /// A foot that ends away from its mark in the goal stance.
    GoalStance {
        /// The foot.
        side: Side,
        /// How far from its mark, m.
        error_m: f32,
        /// The mark.
        goal: Vec2,
        /// Why.
        cause: GoalCause,
    },
    /// The walk does not square up to the goal stance in place: a foot ends too far from its mark.
    NoSquareUp {
        /// How far the worse foot ends from its mark, m (infinite where it never stands).
        off_m: f32,
        /// How near both feet must be for a turn in place, m.
        reach_m: f32,
    },
    /// Keep-out ground stops a foot's turn in place onto the stance's facing short.
    FootTurnBlocked {
        /// The foot.
        side: Side,
        /// How far it turns, rad.
        turned_rad: f32,
        /// How far it was asked to, rad.
        wanted_rad: f32,
    },
    /// A foot of the walk's first step starts away from where the start stance puts it.
    StartStance {
        /// The foot.
        side: Side,
        /// How far, m.
        error_m: f32,
        /// Why.
        cause: StartCause,
    },
    /// The body ends facing away from the facing asked at the end of the path.
    EndFacing {
        /// How far, degrees.
        off_deg: f32,
    },
    /// The body faces away from the facing the path asks, on average.
    MeanFacing {
        /// How far on average, degrees.
        mean_deg: f32,
        /// Why.
        cause: FacingCause,
    },
}

impl fmt::Display for Stride {
    /// `the library's longest step is 0.80 m, 0.96 m stretched by 20%`.
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "the library's longest step is {:.2} m, {:.2} m stretched by {:.0}%",
            self.longest_m,
            self.stretched_m(),
            self.stretch_percent()
        )
    }
}

impl fmt::Display for LagCause {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            LagCause::KeepOut { index, region, crossing: Crossing { from_s, to_s, across_m }, stride } => write!(
                f,
                "keep-out region {index} ({}) covers the path from {from_s:.1} s to {to_s:.1} s ({across_m:.2} m \
                 along it), and no step fits over or beside it ({stride}): the walk keeps off it and falls behind",
                region.describe()
            ),
            LagCause::TooFast { path_mps, library_mps, running } => write!(
                f,
                "the path moves at {path_mps:.2} m/s there, faster than nine in ten of the library's {}steps as \
                 captured (up to {library_mps:.2} m/s)",
                if *running { "running " } else { "" }
            ),
            LagCause::TooSharp { path_rad_s, library_rad_s } => write!(
                f,
                "the path turns {:.0} deg/s there, sharper than nine in ten of the library's steps (up to {:.0} deg/s)",
                path_rad_s.to_degrees(),
                library_rad_s.to_degrees()
            ),
            LagCause::Drifted { library_mps, library_rad_s } => write!(
                f,
                "the library has the speed ({library_mps:.2} m/s) and turn ({:.0} deg/s) for it, but the chosen steps \
                 drifted off",
                library_rad_s.to_degrees()
            ),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Warning::Lag { from_s, to_s, worst_m, cause } => {
                write!(f, "{from_s:.1}-{to_s:.1} s: up to {worst_m:.2} m off the path: {cause}")
            }
            Warning::WalksWhereItRuns { from_s, to_s, pace_mps, walked_mps, limit_mps, library_runs } => write!(
                f,
                "{from_s:.1}-{to_s:.1} s: walking where the path moves at up to {pace_mps:.2} m/s (steps walked at up \
                 to {walked_mps:.2} m/s), past the {limit_mps} m/s anyone walks: {}",
                if *library_runs {
                    "no running step was taken there"
                } else {
                    "the library has no running steps (the bundled running captures join the default library where \
                     the path runs: leave out --library, or in the viewer tick them in the library panel)"
                }
            ),
            Warning::EndsRunning { pace_mps } => write!(
                f,
                "the path stops dead at {pace_mps:.2} m/s, a run, and none of the library's running steps comes to \
                 rest: the walk ends mid-stride; let the path slow to a walk before its end (its last control points \
                 closer together, or the last one held a second or two)"
            ),
            Warning::CadenceMissed { asked_spm, planned_spm } => write!(
                f,
                "the path asks {asked_spm:.0} steps a minute and the plan steps {planned_spm:.0}: the steps' time can be \
                 warped only so far (0.8-1.25 by default), so at this pace the library's steps cannot keep that rhythm"
            ),
            Warning::KeepOut { index, region, times_s, deepest_m, crossing, stride } => {
                let times: Vec<String> = times_s.iter().map(|t| format!("{t:.1} s")).collect();
                write!(
                    f,
                    "keep-out region {index} ({}): {} footprint{} touch it (at {}; up to {deepest_m:.3} m deep): ",
                    region.describe(),
                    times_s.len(),
                    if times_s.len() == 1 { "" } else { "s" },
                    times.join(", "),
                )?;
                match crossing {
                    Some(Crossing { from_s, to_s, across_m }) => write!(
                        f,
                        "it covers the path from {from_s:.1} s to {to_s:.1} s ({across_m:.2} m along it) and no step \
                         fitted beside or over it ({stride})"
                    ),
                    None => write!(f, "it is off the path, but the steps chosen to follow the path land on it"),
                }
            }
            Warning::Stone { index, at, miss_m, cause } => {
                write!(f, "stone {index} at ({:.2}, {:.2}): the nearest footprint is ", at.x, at.y)?;
                if miss_m.is_finite() {
                    write!(f, "{miss_m:.2} m")?;
                } else {
                    write!(f, "infinitely far")?;
                }
                write!(f, " from it: ")?;
                // The stone before this one is the one a gap is measured from.
                let before = index.saturating_sub(1);
                match cause {
                    StoneCause::TooFar { gap_m, stride } => write!(
                        f,
                        "it is {gap_m:.2} m from stone {before}: longer than the library's longest step of {:.2} m \
                         ({:.2} m stretched by {:.0}%)",
                        stride.longest_m,
                        stride.stretched_m(),
                        stride.stretch_percent()
                    ),
                    StoneCause::TooNear { gap_m, shortest_m } => write!(
                        f,
                        "it is {gap_m:.2} m from stone {before}: shorter than the library's shortest step of \
                         {shortest_m:.2} m"
                    ),
                    StoneCause::NoFootprint(side) => {
                        write!(f, "the plan has no {} footprint at all", side.map_or("", Side::name))
                    }
                    StoneCause::NotAdapted => {
                        write!(f, "the steps that fit the path around it could not be adapted onto it")
                    }
                }
            }
            Warning::GoalStance { side, error_m, goal, cause } => {
                write!(
                    f,
                    "goal stance: the {} foot ends {error_m:.2} m from ({:.2}, {:.2}): ",
                    side.name(),
                    goal.x,
                    goal.y
                )?;
                match cause {
                    GoalCause::EndsEarly => write!(f, "the plan ends before the path does"),
                    GoalCause::Width { width_m, fitting, resting } => write!(
                        f,
                        "the stance is {width_m:.2} m wide and {fitting} of the library's {resting} steps that come to \
                         rest land the foot that far from the other (within 20%); the last steps could not be adapted \
                         onto it closer"
                    ),
                }
            }
            Warning::NoSquareUp { off_m, reach_m } => {
                write!(f, "goal stance: the walk does not square up to it in place: a foot ends ")?;
                if off_m.is_finite() {
                    write!(f, "{off_m:.2} m from its mark")?;
                } else {
                    write!(f, "never on its mark")?;
                }
                write!(f, ", and a turn in place ends a walk only with both feet within {reach_m} m of theirs")
            }
            Warning::FootTurnBlocked { side, turned_rad, wanted_rad } => write!(
                f,
                "goal stance: the {} foot turns {:.0} of the {:.0} deg onto the stance's facing: turned further, it \
                 would touch keep-out ground",
                side.name(),
                turned_rad.abs().to_degrees(),
                wanted_rad.abs().to_degrees()
            ),
            Warning::StartStance { side, error_m, cause } => {
                write!(
                    f,
                    "start stance: the {} foot starts {error_m:.2} m from where the stance puts it: ",
                    side.name()
                )?;
                match cause {
                    StartCause::Planner(method) => {
                        write!(f, "the {method} planner does not start from a start stance (use best or beam)")
                    }
                    StartCause::NoStartStep => write!(
                        f,
                        "the steps that start the walk begin with their feet as they were captured, and none of those \
                         that fit the path begins with its feet as this stance has them; a stance as wide as the \
                         walker's own (about 0.2 m), or a path that starts slowly, lets a start step fit"
                    ),
                }
            }
            Warning::EndFacing { off_deg } => {
                write!(f, "the body ends facing {off_deg:.0} deg away from the facing asked at the end of the path")
            }
            Warning::MeanFacing { mean_deg, cause } => {
                write!(f, "the body faces {mean_deg:.0} deg on average from the facing the path asks: ")?;
                match cause {
                    FacingCause::NoStepWalksSo { asked_rad, at_s, nearest_rad } => write!(
                        f,
                        "the path asks to walk {:.0} deg off the body's facing (at {at_s:.1} s) and the library's \
                         nearest step walks {:.0} deg from that",
                        asked_rad.to_degrees(),
                        nearest_rad.to_degrees()
                    ),
                    FacingCause::NotKept { asked_rad } => write!(
                        f,
                        "the library has steps that walk {:.0} deg off the body's facing, but the plan did not keep \
                         to them",
                        asked_rad.to_degrees()
                    ),
                }
            }
        }
    }
}

impl Serialize for Warning {
    /// As its words: `--json` reports carry the sentence a reader sees.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STRIDE: Stride = Stride { longest_m: 0.8, stretch: 1.2 };

    #[test]
    fn a_lag_says_when_how_far_and_why() {
        let lag = |cause| Warning::Lag { from_s: 1.04, to_s: 3.0, worst_m: 0.734, cause }.to_string();
        assert_eq!(
            lag(LagCause::TooFast { path_mps: 2.5, library_mps: 1.61, running: false }),
            "1.0-3.0 s: up to 0.73 m off the path: the path moves at 2.50 m/s there, faster than nine in ten of the \
             library's steps as captured (up to 1.61 m/s)"
        );
        let disc = Region::Circle { centre: Vec2::new(2.0, 0.0), radius_m: 0.5 };
        let crossing = Crossing { from_s: 1.0, to_s: 2.0, across_m: 1.0 };
        assert_eq!(
            lag(LagCause::KeepOut { index: 0, region: disc, crossing, stride: STRIDE }),
            "1.0-3.0 s: up to 0.73 m off the path: keep-out region 0 (circle at (2.00, 0.00), radius 0.50 m) covers \
             the path from 1.0 s to 2.0 s (1.00 m along it), and no step fits over or beside it (the library's \
             longest step is 0.80 m, 0.96 m stretched by 20%): the walk keeps off it and falls behind"
        );
        assert!(
            lag(LagCause::Drifted { library_mps: 1.5, library_rad_s: 1.0 })
                .ends_with("(57 deg/s) for it, but the chosen steps drifted off")
        );
    }

    #[test]
    fn a_stone_names_its_neighbour_and_an_absent_foot() {
        let stone = |miss_m, cause| Warning::Stone { index: 2, at: Vec2::new(4.0, 0.1), miss_m, cause }.to_string();
        assert_eq!(
            stone(0.3, StoneCause::TooFar { gap_m: 1.5, stride: STRIDE }),
            "stone 2 at (4.00, 0.10): the nearest footprint is 0.30 m from it: it is 1.50 m from stone 1: longer than \
             the library's longest step of 0.80 m (0.96 m stretched by 20%)"
        );
        assert_eq!(
            stone(f32::INFINITY, StoneCause::NoFootprint(Some(Side::Left))),
            "stone 2 at (4.00, 0.10): the nearest footprint is infinitely far from it: the plan has no left footprint \
             at all"
        );
    }

    #[test]
    fn touches_of_a_region_are_counted_and_timed() {
        let region = Region::Circle { centre: Vec2::ZERO, radius_m: 0.25 };
        let one = Warning::KeepOut {
            index: 1,
            region,
            times_s: vec![2.04],
            deepest_m: 0.0123,
            crossing: None,
            stride: STRIDE,
        };
        assert_eq!(
            one.to_string(),
            "keep-out region 1 (circle at (0.00, 0.00), radius 0.25 m): 1 footprint touch it (at 2.0 s; up to 0.012 m \
             deep): it is off the path, but the steps chosen to follow the path land on it"
        );
        assert_eq!(serde_json::to_string(&one).expect("JSON"), serde_json::to_string(&one.to_string()).expect("JSON"));
    }

    #[test]
    fn stance_and_facing_warnings_read_as_before() {
        let gait = Warning::WalksWhereItRuns {
            from_s: 0.0,
            to_s: 4.0,
            pace_mps: 3.0,
            walked_mps: 2.5,
            limit_mps: 2.2,
            library_runs: false,
        };
        assert_eq!(
            gait.to_string(),
            "0.0-4.0 s: walking where the path moves at up to 3.00 m/s (steps walked at up to 2.50 m/s), past the 2.2 \
             m/s anyone walks: the library has no running steps (the bundled running captures join the default \
             library where the path runs: leave out --library, or in the viewer tick them in the library panel)"
        );
        assert_eq!(
            Warning::NoSquareUp { off_m: f32::INFINITY, reach_m: 0.1 }.to_string(),
            "goal stance: the walk does not square up to it in place: a foot ends never on its mark, and a turn in \
             place ends a walk only with both feet within 0.1 m of theirs"
        );
        assert_eq!(
            Warning::EndFacing { off_deg: 12.4 }.to_string(),
            "the body ends facing 12 deg away from the facing asked at the end of the path"
        );
    }
}
