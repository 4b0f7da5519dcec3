//! What a character's file holds that footfall does not use, counted while it loads and said once: a file with 14
//! animations of its own, each animating three meshes' morph target weights, printed 42 lines before anything else.
//! What the walk does not use (its own animations, morph targets, meshes off the skeleton, primitives that are not
//! triangles) is one warning; what changes how it looks (no normals) another; each repair the loader made its own.

use std::collections::BTreeSet;
use std::fmt;

/// One thing odd about a character that still loaded, as data; `Display` gives the line the command line prints.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// What the walk leaves out of the file.
    Unused(Unused),
    /// Primitives without normals, lit as flat.
    NoNormals {
        /// How many.
        primitives: usize,
    },
    /// Skin weights that do not sum to 1, renormalised.
    WeightsRenormalised {
        /// Vertices whose weights are off.
        off: usize,
        /// Vertices checked.
        vertices: usize,
        /// The first one, named by mesh, primitive and vertex.
        first: String,
        /// What its weights sum to.
        sum: f32,
    },
}

/// What the walk does not use: one line, the parts that are there joined.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Unused {
    /// Own animations that animate morph target weights.
    pub morph_weights: usize,
    /// Own animations with channels whose keys do not match their values or are out of order.
    pub bad_keys: usize,
    /// Meshes with morph targets (drawn in their base shape).
    pub morph_targets: usize,
    /// Mesh nodes on no joint of the skeleton, by name.
    pub off_skeleton: Vec<String>,
    /// Primitives that are not triangles.
    pub not_drawn: usize,
    /// Their modes, each once, in order.
    pub not_drawn_modes: Vec<String>,
}

/// Things noticed while loading, each counted once per animation, mesh or node it concerns.
#[derive(Debug, Default)]
pub(super) struct Warnings {
    morph_weights: BTreeSet<usize>,
    bad_keys: BTreeSet<usize>,
    morph_targets: BTreeSet<usize>,
    off_skeleton: Vec<String>,
    not_drawn: Vec<String>,
    no_normals: usize,
    repaired: Vec<Warning>,
}

/// `n thing` or `n things`.
fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 { format!("1 {one}") } else { format!("{n} {many}") }
}

/// Up to three names quoted, then how many more.
fn some_names(names: &[String]) -> String {
    let mut shown: Vec<String> = names.iter().take(3).map(|n| format!("'{n}'")).collect();
    if names.len() > 3 {
        shown.push(format!("{} more", names.len() - 3));
    }
    shown.join(", ")
}

impl Warnings {
    /// Animation `index` animates morph target weights.
    pub fn morph_weights(&mut self, index: usize) {
        self.morph_weights.insert(index);
    }

    /// Animation `index` has a channel whose keys do not match its values or are out of order.
    pub fn bad_keys(&mut self, index: usize) {
        self.bad_keys.insert(index);
    }

    /// Mesh `index` has morph targets.
    pub fn morph_targets(&mut self, index: usize) {
        self.morph_targets.insert(index);
    }

    /// A mesh node hangs from no joint of the skeleton.
    pub fn off_skeleton(&mut self, node: String) {
        self.off_skeleton.push(node);
    }

    /// A primitive of `mode` (not triangles).
    pub fn not_drawn(&mut self, mode: &str) {
        self.not_drawn.push(mode.to_string());
    }

    /// A primitive without normals.
    pub fn no_normals(&mut self) {
        self.no_normals += 1;
    }

    /// Numbers the loader repaired, each said once (the checks count what they concern themselves).
    pub fn repaired(&mut self, warning: Warning) {
        self.repaired.push(warning);
    }

    /// The warnings: one for what the walk leaves out and one for what is drawn otherwise, then the repairs; none
    /// when all is well.
    pub fn list(&self) -> Vec<Warning> {
        let unused = Unused {
            morph_weights: self.morph_weights.len(),
            bad_keys: self.bad_keys.len(),
            morph_targets: self.morph_targets.len(),
            off_skeleton: self.off_skeleton.clone(),
            not_drawn: self.not_drawn.len(),
            not_drawn_modes: self.not_drawn.iter().collect::<BTreeSet<_>>().into_iter().cloned().collect(),
        };
        let mut out = Vec::new();
        if unused != Unused::default() {
            out.push(Warning::Unused(unused));
        }
        if self.no_normals > 0 {
            out.push(Warning::NoNormals { primitives: self.no_normals });
        }
        out.extend(self.repaired.iter().cloned());
        out
    }
}

impl fmt::Display for Unused {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let mut own = Vec::new();
        if self.morph_weights > 0 {
            own.push(format!(
                "{} animate morph target weights",
                count(self.morph_weights, "of its own animations", "of its own animations")
            ));
        }
        if self.bad_keys > 0 {
            let n = self.bad_keys;
            let which =
                if own.is_empty() { count(n, "of its own animations", "of its own animations") } else { n.to_string() };
            own.push(format!(
                "{which} {} channels with mismatched or unordered keys",
                if n == 1 { "has" } else { "have" }
            ));
        }
        let mut unused = Vec::new();
        if !own.is_empty() {
            unused.push(format!("{}; footfall does not play them", own.join(" and ")));
        }
        if self.morph_targets > 0 {
            unused.push(format!(
                "{} morph targets, drawn in their base shape",
                count(self.morph_targets, "mesh has", "meshes have")
            ));
        }
        if !self.off_skeleton.is_empty() {
            unused.push(format!(
                "{} on no joint of its skeleton ({}) not drawn",
                count(self.off_skeleton.len(), "mesh", "meshes"),
                some_names(&self.off_skeleton)
            ));
        }
        if self.not_drawn > 0 {
            unused.push(format!(
                "{} not drawn ({}; footfall draws triangles)",
                count(self.not_drawn, "primitive", "primitives"),
                self.not_drawn_modes.join(", ")
            ));
        }
        write!(f, "{}", unused.join("; "))
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Warning::Unused(unused) => write!(f, "{unused}"),
            Warning::NoNormals { primitives } => {
                write!(f, "{} no normals: lit as flat", count(*primitives, "primitive has", "primitives have"))
            }
            Warning::WeightsRenormalised { off, vertices, first, sum } => write!(
                f,
                "the skin weights of {off} of {vertices} vertices do not sum to 1 (first: {first}, {sum:.4}); \
                 renormalised"
            ),
        }
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fourteen_animations_of_morph_weights_are_one_line() {
        let mut w = Warnings::default();
        for animation in 0..14 {
            for _mesh in 0..3 {
                w.morph_weights(animation);
            }
        }
        for mesh in [4, 5, 6, 4] {
            w.morph_targets(mesh);
        }
        let lines: Vec<String> = w.list().iter().map(ToString::to_string).collect();
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert_eq!(
            lines[0],
            "14 of its own animations animate morph target weights; footfall does not play them; 3 meshes have morph \
             targets, drawn in their base shape"
        );
        w.bad_keys(2);
        assert!(w.list()[0].to_string().starts_with("14 of its own animations animate morph target weights and 1 has"));
        assert!(matches!(
            &w.list()[..],
            [Warning::Unused(Unused { morph_weights: 14, bad_keys: 1, morph_targets: 3, .. })]
        ));
        assert!(Warnings::default().list().is_empty());
    }

    #[test]
    fn what_is_drawn_otherwise_is_its_own_line_and_names_are_few() {
        let mut w = Warnings::default();
        for name in ["Plane", "Lamp", "Camera", "Cube", "Cone"] {
            w.off_skeleton(name.into());
        }
        w.no_normals();
        w.no_normals();
        let lines: Vec<String> = w.list().iter().map(ToString::to_string).collect();
        assert_eq!(
            lines,
            [
                "5 meshes on no joint of its skeleton ('Plane', 'Lamp', 'Camera', 2 more) not drawn",
                "2 primitives have no normals: lit as flat"
            ]
        );
    }
}
