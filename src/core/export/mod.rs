//! Writing a stitched walk for other tools: a GLB with the character and one animation.

mod glb;

pub use glb::write_glb;
