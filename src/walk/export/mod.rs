//! Writing a stitched walk for other tools: a GLB with the character and one animation, and BVH on one skeleton.

mod bvh;
mod glb;

pub use bvh::{
    BvhUnits, SkeletonWalk, bvh_on_most_used_skeleton, bvh_text, most_used_source, skeleton_walk, standing_source,
    standing_take, stitch_onto_skeleton, write_bvh, ROTATION_ORDERS, euler_near, rotation_channels, rotation_orders,
};
pub use glb::{glb_container, write_glb};
