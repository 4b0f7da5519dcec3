//! Helpers shared by the test modules.

#[cfg(feature = "render")]
pub mod snapshot;
