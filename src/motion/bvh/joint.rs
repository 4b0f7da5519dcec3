//! What the hierarchy section describes: joints and their channels.

use glam::Vec3;

/// One animation channel of a joint, as written after `CHANNELS`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Channel {
    /// Translation along X.
    Xposition,
    /// Translation along Y.
    Yposition,
    /// Translation along Z.
    Zposition,
    /// Rotation about X, degrees in the file.
    Xrotation,
    /// Rotation about Y, degrees in the file.
    Yrotation,
    /// Rotation about Z, degrees in the file.
    Zrotation,
}

impl Channel {
    pub(super) fn parse(token: &str) -> Option<Self> {
        // Exporters disagree on case ("Xrotation", "XROTATION", "xRotation"); the meaning does not.
        let lower = token.to_ascii_lowercase();
        Some(match lower.as_str() {
            "xposition" => Self::Xposition,
            "yposition" => Self::Yposition,
            "zposition" => Self::Zposition,
            "xrotation" => Self::Xrotation,
            "yrotation" => Self::Yrotation,
            "zrotation" => Self::Zrotation,
            _ => return None,
        })
    }

    /// True for the three translation channels.
    pub fn is_position(self) -> bool {
        matches!(self, Self::Xposition | Self::Yposition | Self::Zposition)
    }
}

/// A joint of the hierarchy, in file order (a parent always comes before its children).
#[derive(Clone, Debug, PartialEq)]
pub struct BvhJoint {
    /// Name as written after `ROOT`/`JOINT` (the rest of that line, so names with spaces survive).
    pub name: String,
    /// Index of the parent joint; `None` for a root.
    pub parent: Option<usize>,
    /// `OFFSET` from the parent, in file units.
    pub offset: Vec3,
    /// Channels in the file's order for this joint.
    pub channels: Vec<Channel>,
    /// Index of this joint's first channel within a frame's values.
    pub first_channel: usize,
    /// Offset of an `End Site` below this joint, if any.
    pub end_site: Option<Vec3>,
    /// Line where the joint is declared.
    pub line: usize,
}
