//! The tools' side of the state: one kind of tool a file, each with its press, its right click and the grabs it
//! makes; [`Tool`] picks the kind and the state goes through it.

mod grab;
mod keep_out;
mod kind;
mod points;
mod stances;
mod stones;
mod tool;

pub use grab::{End, Grab, Item};
pub use keep_out::{DEFAULT_RADIUS_M, DEFAULT_SQUARE_M, MIN_RADIUS_M, MIN_SIDE_M, rectangle};
pub use points::FACING_HANDLE_M;
pub use stances::{DEFAULT_STANCE_WIDTH_M, stance_at, stance_centre, stance_handle};
pub use tool::Tool;
