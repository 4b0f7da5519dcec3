//! `footfall view`: a winit window drawing the [`Viewer`] through the renderer's one draw path, with its egui panel.
//!
//! Left drag orbits, right or middle drag (or shift + left) pans, the wheel zooms; a left click on the ground adds
//! a control point (ctrl inserts it into the nearest segment), dragging a point moves it, a right click or `Delete`
//! removes it, and dragging the arrow at the selected point sets the way it faces. The other tools (panel, or keys
//! `1`–`5`; `Esc` goes back to points) place and drag what the path asks instead: the goal stance, keep-out discs
//! and rectangles, stones ([`AppState::press`](super::state::AppState::press)). `Space` plays, the arrows step
//! frames, `F` frames everything, ctrl+Z / ctrl+Y undo and redo. Every edit refits on a worker thread after a short
//! debounce, so a frame is never held up by planning. Files dropped onto the window open as the panel's fields open
//! them ([`Viewer::drop_file`]); the fields have the clipboard.

use std::sync::Arc;
use std::time::Instant;

use glam::{Vec2, Vec3};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use super::state::{Grab, Tool};
use super::ui_paint::{UiFrame, UiPainter};
use super::viewer::{SaveKind, ScriptAction, Viewer, ViewerInputs};
use crate::Error;
use crate::error::DisplayError;
use crate::render::renderer::MSAA_SAMPLES;
use crate::render::{GpuContext, HEADLESS_FORMAT, RenderError, Renderer, render_offscreen_with};

struct Gpu {
    window: Arc<Window>,
    ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    egui_state: egui_winit::State,
    painter: UiPainter,
    /// The headless path's renderer and egui painter, for screenshots, built after the first frame so they do not
    /// delay it; the painter is fed every frame's textures (the first frame's from `early_textures`).
    shots: Option<(Renderer, UiPainter)>,
    early_textures: Vec<egui::TexturesDelta>,
}

impl Drop for Gpu {
    fn drop(&mut self) {
        // Closed before the screenshot painter took them: egui asserts in debug builds that no delta is dropped.
        self.early_textures.iter_mut().for_each(egui::TexturesDelta::clear);
    }
}

/// Why a screenshot was not written; the viewer shows the message in its panel.
#[derive(Debug, thiserror::Error)]
enum ScreenshotError {
    /// Asked for before the window had its GPU.
    #[error("no GPU yet")]
    NoGpuYet,
    /// Asked for on the first frame, before the headless renderer behind screenshots is built.
    #[error("the screenshot renderer is not ready")]
    NotReady,
    /// Drawing or reading the frame back failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The PNG could not be encoded or written.
    #[error(transparent)]
    Write(#[from] Error),
}

/// The viewer in a window: the [`Viewer`], the GPU and the pointer's state.
/// How far past the panel's edge a press still grabs the edge, points (egui's side resize grab radius is 5).
const PANEL_GRAB_PT: f32 = 6.0;

/// The slot in [`WindowApp::buttons`] of a mouse button the scene uses.
fn button_index(button: MouseButton) -> Option<usize> {
    match button {
        MouseButton::Left => Some(0),
        MouseButton::Right => Some(1),
        MouseButton::Middle => Some(2),
        _ => None,
    }
}

struct WindowApp {
    viewer: Viewer,
    egui: egui::Context,
    gpu: Option<Gpu>,
    last_frame: Instant,
    cursor: Vec2,
    buttons: [bool; 3],
    shift: bool,
    ctrl: bool,
    /// What the left button's press picked up.
    grab: Option<Grab>,
    drag_moved: bool,
    press_at: Vec2,
    frames: u64,
    first_frame_s: Option<f64>,
}

impl WindowApp {
    fn new(inputs: ViewerInputs) -> Self {
        let egui = egui::Context::default();
        super::panel::setup(&egui);
        Self {
            viewer: Viewer::new(inputs),
            egui,
            gpu: None,
            last_frame: Instant::now(),
            cursor: Vec2::ZERO,
            buttons: [false; 3],
            shift: false,
            ctrl: false,
            grab: None,
            drag_moved: false,
            press_at: Vec2::ZERO,
            frames: 0,
            first_frame_s: None,
        }
    }

    /// Writes the current view, interface included, through the headless path.
    fn screenshot(&mut self, file: &std::path::Path, ui: &UiFrame) -> Result<(), ScreenshotError> {
        let scene = self.viewer.scene();
        let Some(gpu) = &mut self.gpu else { return Err(ScreenshotError::NoGpuYet) };
        let (w, h) = (gpu.config.width, gpu.config.height);
        let Some((renderer, painter)) = &mut gpu.shots else { return Err(ScreenshotError::NotReady) };
        let ctx = &gpu.ctx;
        let (frame, _) =
            render_offscreen_with(ctx, renderer, &scene, w, h, |view| painter.paint(ctx, view, (w, h), ui))?;
        let rgb: Vec<u8> = frame.rgba8.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
        Ok(crate::plot::write_png(file, &rgb, frame.width, frame.height)?)
    }

    fn handle_mouse(&mut self, event: &WindowEvent) {
        let now = self.viewer.now();
        match event {
            WindowEvent::CursorMoved { position, .. } => {
                let p = Vec2::new(position.x as f32, position.y as f32);
                let delta = p - self.cursor;
                self.cursor = p;
                if let Some(k) = self.viewer.footprint_at(p) {
                    self.viewer.hovered = Some(k);
                }
                if let Some(grab) = &mut self.grab {
                    if let Some(g) = self.viewer.ground_at(p) {
                        self.viewer.state.drag(grab, g, now);
                        self.drag_moved = true;
                    }
                } else if self.buttons[0] && !self.shift {
                    self.viewer.camera.orbit(-delta.x * 0.008, delta.y * 0.008);
                    self.drag_moved |= (p - self.press_at).length() > 3.0;
                } else if self.buttons[1] || self.buttons[2] || (self.buttons[0] && self.shift) {
                    self.viewer.camera.pan(delta, self.viewer.size_px().y);
                    self.drag_moved = true;
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let Some(index) = button_index(*button) else { return };
                let pressed = *state == ElementState::Pressed;
                self.buttons[index] = pressed;
                let ground = self.viewer.ground_at(self.cursor);
                let radius = self.viewer.pick_radius_m();
                if pressed {
                    self.press_at = self.cursor;
                    self.drag_moved = false;
                    // Shift + left pans whatever the tool.
                    if index == 0
                        && !self.shift
                        && let Some(g) = ground
                    {
                        self.grab = self.viewer.state.press(g, radius, now);
                    }
                    if index == 1
                        && let Some(g) = ground
                    {
                        self.viewer.state.remove_at(g, radius, now);
                    }
                } else if index == 0
                    && self.grab.take().is_none()
                    && !self.drag_moved
                    && self.viewer.state.tool == Tool::Points
                    && let Some(g) = ground
                {
                    // A click on a footprint is about that step; anywhere else on the ground it adds a point.
                    if let Some(k) = self.viewer.footprint_at(self.cursor) {
                        self.viewer.click_footprint(k, self.cursor);
                    } else if self.ctrl {
                        self.viewer.state.insert_point(g, now)
                    } else {
                        self.viewer.state.add_point(g, now)
                    }
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => *y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                // Zoom towards the cursor: move the target a share of the way to the ground point under it.
                let factor = 0.9f32.powf(lines);
                if let Some(g) = self.viewer.ground_at(self.cursor) {
                    let towards = Vec3::new(g.x, 0.0, g.y) - self.viewer.camera.target;
                    self.viewer.camera.target += towards * (1.0 - factor);
                }
                self.viewer.camera.zoom(factor);
            }
            _ => {}
        }
    }

    fn handle_key(&mut self, key: &Key, pressed: bool) {
        if !pressed {
            return;
        }
        let now = self.viewer.now();
        let step = 1.0 / 60.0;
        match key {
            Key::Named(NamedKey::Space) => self.viewer.state.playback_mut().toggle(),
            Key::Named(NamedKey::ArrowRight) => self.viewer.state.playback_mut().step(step),
            Key::Named(NamedKey::ArrowLeft) => self.viewer.state.playback_mut().step(-step),
            Key::Named(NamedKey::Delete) | Key::Named(NamedKey::Backspace) => self.viewer.state.delete_selected(now),
            Key::Named(NamedKey::Escape) => self.viewer.state.set_tool(Tool::Points),
            Key::Character(c) if !self.ctrl && matches!(c.as_str(), "1" | "2" | "3" | "4" | "5" | "6") => {
                let k = usize::from(c.as_bytes()[0] - b'1');
                self.viewer.state.set_tool(Tool::ALL[k]);
            }
            Key::Character(c) if c.eq_ignore_ascii_case("f") => self.viewer.frame_all(),
            Key::Character(c) if self.ctrl && c.eq_ignore_ascii_case("z") => {
                self.viewer.state.undo(now);
            }
            Key::Character(c) if self.ctrl && c.eq_ignore_ascii_case("y") => {
                self.viewer.state.redo(now);
            }
            _ => {}
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let dt = self.last_frame.elapsed().as_secs_f32().min(0.1);
        self.last_frame = Instant::now();
        self.viewer.update(dt);
        let action = self.viewer.script_step();
        if action == Some(ScriptAction::Quit) {
            event_loop.exit();
            return;
        }
        let scene = self.viewer.scene();
        let Some(gpu) = &mut self.gpu else { return };
        self.viewer.set_viewport(Vec2::new(gpu.config.width as f32, gpu.config.height as f32));
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f) | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            _ => {
                gpu.surface.configure(&gpu.ctx.device, &gpu.config);
                return;
            }
        };
        let view = frame.texture.create_view(&Default::default());
        gpu.renderer.render_frame(&view, (gpu.config.width, gpu.config.height), &scene);
        let input = gpu.egui_state.take_egui_input(&gpu.window);
        let mut output = self.egui.run_ui(input, |ui| self.viewer.ui(ui));
        gpu.egui_state.handle_platform_output(&gpu.window, output.platform_output);
        let ui = UiFrame {
            jobs: self.egui.tessellate(output.shapes, output.pixels_per_point),
            pixels_per_point: output.pixels_per_point,
        };
        gpu.painter.update_textures(&gpu.ctx, &output.textures_delta);
        match &mut gpu.shots {
            Some((_, shots)) => shots.update_textures(&gpu.ctx, &output.textures_delta),
            None => gpu.early_textures.push(output.textures_delta.clone()),
        }
        gpu.painter.paint(&gpu.ctx, &view, (gpu.config.width, gpu.config.height), &ui);
        gpu.window.pre_present_notify();
        gpu.ctx.queue.present(frame);
        let shot = match action {
            Some(ScriptAction::Screenshot(file)) => Some((file, false)),
            _ => self.viewer.screenshot_wanted.take().map(|f| (f, true)),
        };
        // A scripted screenshot leaves the status line alone, so the picture shows what the user would see.
        if let Some((file, from_panel)) = shot {
            match self.screenshot(&file, &ui) {
                written if from_panel => self.viewer.saved(SaveKind::Screenshot, &file, written),
                Ok(()) => {}
                Err(e) => self.viewer.error = Some(e.to_string()),
            }
        }
        let Some(gpu) = &mut self.gpu else { return };
        gpu.painter.free_textures(&output.textures_delta);
        if let Some((_, shots)) = &mut gpu.shots {
            shots.free_textures(&output.textures_delta);
        } else if self.frames >= 1 {
            let mut shots = (Renderer::new(&gpu.ctx, HEADLESS_FORMAT), UiPainter::new(&gpu.ctx, HEADLESS_FORMAT));
            for mut delta in gpu.early_textures.drain(..) {
                shots.1.update_textures(&gpu.ctx, &delta);
                shots.1.free_textures(&delta);
                delta.clear();
            }
            gpu.shots = Some(shots);
        }
        // Applied above; egui checks in debug builds that none is dropped unapplied.
        output.textures_delta.clear();
        self.frames += 1;
        let now = self.viewer.now();
        if self.first_frame_s.is_none() {
            self.first_frame_s = Some(now);
            let samples = gpu.renderer.samples();
            eprintln!("first frame after {:.0} ms on {}, {samples}× MSAA", now * 1e3, gpu.ctx.describe());
        }
        if self.frames.is_multiple_of(300) {
            eprintln!("{} frames, {:.1} fps overall", self.frames, self.frames as f64 / now.max(1e-3));
        }
        // Frames only while something moves: idle, the viewer waits for input and leaves the CPU to the planner.
        let repaint = output.viewport_output.get(&egui::ViewportId::ROOT).is_some_and(|v| v.repaint_delay.is_zero());
        if repaint || self.viewer.needs_frames() {
            gpu.window.request_redraw();
        }
    }
}

impl ApplicationHandler for WindowApp {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        let attributes = Window::default_attributes()
            .with_title("footfall")
            .with_inner_size(winit::dpi::PhysicalSize::new(1280u32, 720u32));
        let window = match event_loop.create_window(attributes) {
            Ok(w) => Arc::new(w),
            Err(e) => {
                eprintln!("error: cannot open a window: {e}");
                event_loop.exit();
                return;
            }
        };
        let desc =
            wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(event_loop.owned_display_handle()));
        let instance = wgpu::Instance::new(desc);
        let surface = match instance.create_surface(window.clone()) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: cannot draw into the window: {e}");
                event_loop.exit();
                return;
            }
        };
        let ctx = match GpuContext::for_surface(instance, &surface) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: {e}");
                event_loop.exit();
                return;
            }
        };
        let size = window.inner_size();
        let caps = surface.get_capabilities(&ctx.adapter);
        let format = caps.formats.iter().copied().find(|f| f.is_srgb()).unwrap_or(caps.formats[0]);
        let Some(mut config) = surface.get_default_config(&ctx.adapter, size.width.max(1), size.height.max(1)) else {
            eprintln!("error: the GPU cannot draw into this window");
            event_loop.exit();
            return;
        };
        config.format = format;
        config.present_mode = wgpu::PresentMode::AutoVsync;
        surface.configure(&ctx.device, &config);
        // A CPU rasteriser pays for every sample: the window trades 4× MSAA for about 1.6× the frame rate there
        // (FOOTFALL_MSAA=4 brings it back). Screenshots and headless frames keep 4×.
        let preferred = if ctx.adapter.get_info().device_type == wgpu::DeviceType::Cpu { 1 } else { MSAA_SAMPLES };
        let renderer = Renderer::with_samples(&ctx, format, preferred);
        let egui_state = egui_winit::State::new(
            self.egui.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        let painter = UiPainter::new(&ctx, format);
        self.gpu = Some(Gpu {
            window,
            ctx,
            surface,
            config,
            renderer,
            egui_state,
            painter,
            shots: None,
            early_textures: vec![],
        });
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gpu) = &mut self.gpu else { return };
        let consumed = gpu.egui_state.on_window_event(&gpu.window, &event).consumed;
        match &event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                gpu.config.width = size.width.max(1);
                gpu.config.height = size.height.max(1);
                gpu.surface.configure(&gpu.ctx.device, &gpu.config);
            }
            WindowEvent::ModifiersChanged(m) => {
                self.shift = m.state().shift_key();
                self.ctrl = m.state().control_key();
            }
            WindowEvent::RedrawRequested => {
                self.redraw(event_loop);
                return;
            }
            // One event per file when several are dropped at once; BVH files among them make one rebuild.
            WindowEvent::DroppedFile(file) => self.viewer.drop_file(file.clone()),
            WindowEvent::KeyboardInput { event, .. } if !consumed => {
                self.handle_key(&event.logical_key, event.state == ElementState::Pressed)
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let pressed = *state == ElementState::Pressed;
                // The panel's resize handle reaches a few pixels past its edge, where egui does not claim the
                // press: a press there belongs to the panel, or the scene would orbit while the edge is dragged.
                let grab_px = PANEL_GRAB_PT * gpu.window.scale_factor() as f32;
                let in_scene = !consumed && self.cursor.x > self.viewer.panel_px() + grab_px;
                // A release always ends what its press started in the scene, wherever egui thinks it is.
                let held = button_index(*button).is_some_and(|i| self.buttons[i]);
                if (pressed && in_scene) || (!pressed && held) {
                    self.handle_mouse(&event);
                }
            }
            _ if !consumed => self.handle_mouse(&event),
            _ => {}
        }
        // Any input may change what is shown.
        if let Some(gpu) = &self.gpu {
            gpu.window.request_redraw();
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // Idle (nothing playing, planned or scripted), the viewer sleeps until the next input event.
        event_loop.set_control_flow(winit::event_loop::ControlFlow::Wait);
        if let Some(gpu) = &self.gpu
            && self.viewer.needs_frames()
        {
            gpu.window.request_redraw();
        }
    }
}

/// Opens the window and runs until it is closed (or the script says `quit`).
pub fn run(inputs: ViewerInputs) -> Result<(), Error> {
    let event_loop = EventLoop::new().map_err(DisplayError::Open)?;
    let mut app = WindowApp::new(inputs);
    Ok(event_loop.run_app(&mut app).map_err(DisplayError::EventLoop)?)
}
