//! Writing a stitched walk for other tools: a GLB with the character and one animation, and BVH on the source
//! skeleton.

mod bvh;
mod glb;

pub use bvh::{SkeletonWalk, bvh_text, stitch_skeleton, write_bvh};
pub use glb::write_glb;
