//! Writing a stitched walk for other tools: a GLB with the character and one animation, and BVH on one skeleton.

mod bvh;
mod glb;

pub use bvh::{
    BvhUnits, ROTATION_ORDERS, SkeletonWalk, bvh_on_most_used_skeleton, bvh_text, euler_near, most_used_source,
    rotation_channels, rotation_orders, skeleton_walk, standing_source, standing_take, stitch_onto_skeleton, write_bvh,
};
pub use glb::{glb_container, write_glb};
