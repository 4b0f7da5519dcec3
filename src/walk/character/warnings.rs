//! What a character's file holds that footfall does not use, counted while it loads and said once: a file with 14
//! animations of its own, each animating three meshes' morph target weights, printed 42 lines before anything else.
//! What the walk does not use (its own animations, morph targets, meshes off the skeleton, primitives that are not
//! triangles) is one line; what changes how it looks (no normals) another.

use std::collections::BTreeSet;

/// Things noticed while loading, each counted once per animation, mesh or node it concerns.
#[derive(Debug, Default)]
pub(super) struct Warnings {
    morph_weights: BTreeSet<usize>,
    bad_keys: BTreeSet<usize>,
    morph_targets: BTreeSet<usize>,
    off_skeleton: Vec<String>,
    not_drawn: Vec<String>,
    no_normals: usize,
    repaired: Vec<String>,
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

    /// Numbers the loader repaired, said in one line each (the checks count what they concern themselves).
    pub fn repaired(&mut self, line: String) {
        self.repaired.push(line);
    }

    /// The warnings, one line for what the walk leaves out and one for what is drawn otherwise; none when all is
    /// well.
    pub fn lines(&self) -> Vec<String> {
        let mut own = Vec::new();
        if !self.morph_weights.is_empty() {
            own.push(format!(
                "{} animate morph target weights",
                count(self.morph_weights.len(), "of its own animations", "of its own animations")
            ));
        }
        if !self.bad_keys.is_empty() {
            let n = self.bad_keys.len();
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
        if !self.morph_targets.is_empty() {
            unused.push(format!(
                "{} morph targets, drawn in their base shape",
                count(self.morph_targets.len(), "mesh has", "meshes have")
            ));
        }
        if !self.off_skeleton.is_empty() {
            unused.push(format!(
                "{} on no joint of its skeleton ({}) not drawn",
                count(self.off_skeleton.len(), "mesh", "meshes"),
                some_names(&self.off_skeleton)
            ));
        }
        if !self.not_drawn.is_empty() {
            let modes: BTreeSet<&str> = self.not_drawn.iter().map(String::as_str).collect();
            unused.push(format!(
                "{} not drawn ({}; footfall draws triangles)",
                count(self.not_drawn.len(), "primitive", "primitives"),
                modes.into_iter().collect::<Vec<_>>().join(", ")
            ));
        }
        let mut lines = Vec::new();
        if !unused.is_empty() {
            lines.push(unused.join("; "));
        }
        if self.no_normals > 0 {
            lines.push(format!(
                "{} no normals: lit as flat",
                count(self.no_normals, "primitive has", "primitives have")
            ));
        }
        lines.extend(self.repaired.iter().cloned());
        lines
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
        let lines = w.lines();
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert_eq!(
            lines[0],
            "14 of its own animations animate morph target weights; footfall does not play them; 3 meshes have morph \
             targets, drawn in their base shape"
        );
        w.bad_keys(2);
        assert!(w.lines()[0].starts_with("14 of its own animations animate morph target weights and 1 has channels"));
        assert!(Warnings::default().lines().is_empty());
    }

    #[test]
    fn what_is_drawn_otherwise_is_its_own_line_and_names_are_few() {
        let mut w = Warnings::default();
        for name in ["Plane", "Lamp", "Camera", "Cube", "Cone"] {
            w.off_skeleton(name.into());
        }
        w.no_normals();
        w.no_normals();
        let lines = w.lines();
        assert_eq!(
            lines,
            [
                "5 meshes on no joint of its skeleton ('Plane', 'Lamp', 'Camera', 2 more) not drawn",
                "2 primitives have no normals: lit as flat"
            ]
        );
    }
}
