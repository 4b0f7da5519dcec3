//! The GPU renderer (wgpu, WGSL in `shaders/`): one draw path for the window and for headless PNG frames.

pub mod animation;
pub mod apng;
pub mod context;
pub mod gpu_data;
pub mod headless;
pub mod pipelines;
pub mod renderer;

pub use context::{GpuContext, LAVAPIPE_INSTALL, RenderError};
pub use headless::{
    Frame, FrameTimings, HEADLESS_FORMAT, Headless, render_offscreen, render_offscreen_part, render_offscreen_with,
};
pub use renderer::Renderer;
