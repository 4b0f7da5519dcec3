//! `footfall view`: a winit window drawing the scene through the renderer's one draw path, with an egui panel.
//!
//! Left drag orbits, right or middle drag (or shift + left) pans, the wheel zooms; a left click on the ground adds
//! a control point (ctrl inserts it into the nearest segment), dragging a point moves it, a right click or `Delete`
//! removes it; `Space` plays, the arrows step frames, `F` frames everything, ctrl+Z / ctrl+Y undo and redo. Every
//! edit refits on a worker thread after a short debounce, so a frame is never held up by planning.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};
use std::time::Instant;

use glam::{Vec2, Vec3};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use super::state::{AppState, Timing};
use crate::core::Error;
use crate::core::camera::OrbitCamera;
use crate::core::character::Character;
use crate::core::fit::{Method, fit};
use crate::core::library::Library;
use crate::core::metrics::{PlanMetrics, lag_warnings, measure};
use crate::core::plan::Plan;
use crate::core::retarget::BoneMap;
use crate::core::scene_build::{Moment, PosedCharacter, build_scene};
use crate::core::stitch::{StitchOptions, Walk, stitch};
use crate::core::walk_metrics::{WalkMetrics, measure_walk};
use crate::render::{GpuContext, HEADLESS_FORMAT, Renderer, render_offscreen};

/// What the viewer starts with.
pub struct ViewerInputs {
    /// The step library.
    pub library: Arc<Library>,
    /// The character.
    pub character: Arc<Character>,
    /// Its bone map.
    pub map: BoneMap,
    /// Initial control points.
    pub points: Vec<Vec2>,
    /// Scripted actions, one per frame once the first refit is done (for tests and screenshots).
    pub script: Vec<String>,
}

/// A finished refit.
struct Fitted {
    plan: Plan,
    walk: Walk,
    plan_metrics: PlanMetrics,
    walk_metrics: WalkMetrics,
    path: crate::core::path::Path,
}

struct Gpu {
    window: Arc<Window>,
    ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    shots: Option<Renderer>,
}

/// The running viewer.
pub struct Viewer {
    inputs: ViewerInputs,
    state: AppState,
    camera: OrbitCamera,
    egui: egui::Context,
    gpu: Option<Gpu>,
    fitted: Option<Fitted>,
    pending: Option<Receiver<Result<Fitted, String>>>,
    status: String,
    clock: Instant,
    last_frame: Instant,
    cursor: Vec2,
    buttons: [bool; 3],
    shift: bool,
    ctrl: bool,
    dragging_point: Option<usize>,
    drag_moved: bool,
    press_at: Vec2,
    frames: u64,
    first_frame_s: Option<f64>,
    error: Option<String>,
    screenshot_wanted: Option<std::path::PathBuf>,
    follow: bool,
    refocus: bool,
    path_file: String,
    method: Method,
    /// Footprint under the cursor, or the last one clicked (an index into `Plan::footprints`).
    hovered: Option<usize>,
    /// Time and place of the last click on a footprint, for double clicks.
    last_click: Option<(f64, Vec2)>,
}

fn refit(inputs: &ViewerInputs, state: &AppState, method: Method) -> Receiver<Result<Fitted, String>> {
    let (tx, rx) = channel();
    let (library, character, map) = (inputs.library.clone(), inputs.character.clone(), inputs.map.clone());
    let path = state.path();
    std::thread::spawn(move || {
        let result = (|| -> Result<Fitted, String> {
            let path = path.map_err(|e| e.to_string())?;
            let started = Instant::now();
            let plan = fit(&library, &path, method).map_err(|e| e.to_string())?;
            let mut plan_metrics = measure(&plan, &path, started.elapsed().as_secs_f64() * 1e3);
            plan_metrics.warnings = lag_warnings(&plan, &path, &library);
            let walk =
                stitch(&library, &plan, &character, &map, &StitchOptions::default()).map_err(|e| e.to_string())?;
            let walk_metrics = measure_walk(&walk, &character, &path);
            Ok(Fitted { plan, walk, plan_metrics, walk_metrics, path })
        })();
        let _ = tx.send(result);
    });
    rx
}

impl Viewer {
    /// A viewer over `inputs`.
    pub fn new(inputs: ViewerInputs) -> Self {
        let state = AppState::new(inputs.points.clone());
        let now = Instant::now();
        Self {
            inputs,
            state,
            camera: OrbitCamera::default(),
            egui: egui::Context::default(),
            gpu: None,
            fitted: None,
            pending: None,
            status: "fitting…".into(),
            clock: now,
            last_frame: now,
            cursor: Vec2::ZERO,
            buttons: [false; 3],
            shift: false,
            ctrl: false,
            dragging_point: None,
            drag_moved: false,
            press_at: Vec2::ZERO,
            frames: 0,
            first_frame_s: None,
            error: None,
            screenshot_wanted: None,
            follow: false,
            refocus: false,
            path_file: "out/path.json".into(),
            method: Method::default(),
            hovered: None,
            last_click: None,
        }
    }

    fn now(&self) -> f64 {
        self.clock.elapsed().as_secs_f64()
    }

    fn size(&self) -> Vec2 {
        self.gpu.as_ref().map_or(Vec2::new(1280.0, 720.0), |g| Vec2::new(g.config.width as f32, g.config.height as f32))
    }

    fn ground_at(&self, cursor: Vec2) -> Option<Vec2> {
        let size = self.size();
        let ndc = Vec2::new(cursor.x / size.x * 2.0 - 1.0, 1.0 - cursor.y / size.y * 2.0);
        self.camera.ground_point(ndc, size.x / size.y)
    }

    fn frame_all(&mut self) {
        let mut points: Vec<Vec3> = self.state.points.iter().map(|p| Vec3::new(p.x, 0.0, p.y)).collect();
        if let Some(f) = &self.fitted {
            points.extend(f.plan.footprints().iter().map(|p| Vec3::new(p.position.x, 0.0, p.position.y)));
        }
        points.push(Vec3::new(0.0, 1.6, 0.0) + points.first().copied().unwrap_or(Vec3::ZERO));
        let size = self.size();
        self.camera.frame_all(&points, size.x / size.y);
    }

    fn run_script_step(&mut self) {
        // Scripts wait for a refit in flight, so a screenshot shows the result of the edits before it.
        if self.inputs.script.is_empty() || self.pending.is_some() || self.state.dirty_since.is_some() {
            return;
        }
        let command = self.inputs.script.remove(0);
        let now = self.now();
        let words: Vec<&str> = command.split_whitespace().collect();
        match words.as_slice() {
            ["add", xz] => {
                if let Some((x, z)) = xz.split_once(',').and_then(|(x, z)| Some((x.parse().ok()?, z.parse().ok()?))) {
                    self.state.add_point(Vec2::new(x, z), now);
                }
            }
            ["play"] => self.state.playing = true,
            ["frame"] => self.frame_all(),
            ["time", t] => self.state.time_s = t.parse().unwrap_or(0.0),
            ["wait", n] => {
                let n: usize = n.parse().unwrap_or(0);
                for _ in 1..n {
                    self.inputs.script.insert(0, "noop".into());
                }
            }
            ["screenshot", file] => {
                if let Err(e) = self.screenshot(std::path::Path::new(file)) {
                    self.status = e;
                }
            }
            ["quit"] => self.inputs.script.insert(0, "quit".into()),
            _ => {}
        }
    }

    /// Writes the current view (scene, no UI) through the headless path.
    fn screenshot(&mut self, file: &std::path::Path) -> Result<(), String> {
        let scene = self.scene();
        let size = self.size();
        let Some(gpu) = &mut self.gpu else { return Err("no GPU yet".into()) };
        let shots = gpu.shots.get_or_insert_with(|| Renderer::new(&gpu.ctx, HEADLESS_FORMAT));
        let (frame, _) =
            render_offscreen(&gpu.ctx, shots, &scene, size.x as u32, size.y as u32).map_err(|e| e.to_string())?;
        let rgb: Vec<u8> = frame.rgba8.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
        crate::plot::write_png(file, &rgb, frame.width, frame.height).map_err(|e| e.to_string())?;
        self.status = format!("screenshot written to {}", file.display());
        Ok(())
    }

    fn scene(&self) -> crate::core::scene::Scene {
        let Some(f) = &self.fitted else {
            let mut scene = crate::core::scene::Scene { camera: self.camera, ..Default::default() };
            scene.dots.extend(self.state.points.iter().map(|p| crate::core::scene::Dot {
                position: Vec3::new(p.x, 0.0, p.y),
                color: crate::core::scene::srgb(220, 30, 30, 1.0),
                diameter_px: 9.0,
            }));
            return scene;
        };
        let pose = f.walk.poses[f.walk.frame_at(self.state.time_s)].clone();
        let posed =
            PosedCharacter { character: &self.inputs.character, pose, world_from_model: f.walk.world_from_model };
        let moment =
            Moment { path: Some(&f.path), plan: Some(&f.plan), character: Some(posed), time_s: self.state.time_s };
        let mut scene = build_scene(&moment, &self.state.layers, self.camera);
        if let Some(i) = self.state.selected.and_then(|i| self.state.points.get(i)) {
            scene.dots.push(crate::core::scene::Dot {
                position: Vec3::new(i.x, 0.0, i.y),
                color: crate::core::scene::srgb(255, 200, 40, 1.0),
                diameter_px: 14.0,
            });
        }
        scene
    }

    fn ui(&mut self, ui: &mut egui::Ui) {
        let now = self.now();
        egui::Panel::left("controls").default_size(260.0).show(ui, |ui| {
            ui.heading("footfall");
            if self.state.points.len() < 2 {
                ui.label("click on the ground to add control points (two at least)");
            } else {
                ui.label(&self.status);
                if let Some(e) = &self.error {
                    ui.colored_label(egui::Color32::from_rgb(200, 40, 40), e);
                }
            }
            ui.separator();
            ui.label(format!("{} control points", self.state.points.len()));
            let (mut by_speed, mut value) = match self.state.timing {
                Timing::Spacing(s) => (false, s),
                Timing::Speed(v) => (true, v),
            };
            let mut changed = ui.checkbox(&mut by_speed, "one speed for the whole path").changed();
            if changed {
                value = 1.0;
            }
            let slider = if by_speed {
                egui::Slider::new(&mut value, 0.2..=2.5).text("m/s")
            } else {
                egui::Slider::new(&mut value, 0.3..=3.0).text("s between points")
            };
            changed |= ui.add(slider).changed();
            if changed {
                self.state.timing = if by_speed { Timing::Speed(value) } else { Timing::Spacing(value) };
                self.state.mark_dirty(now);
            }
            ui.horizontal(|ui| {
                for name in crate::core::path::BUILTIN_NAMES {
                    if ui.button(name).clicked()
                        && let Some(path) = crate::core::path::PathFile::builtin(name)
                    {
                        self.state.replace_points(path.points().iter().map(|p| p.position).collect(), now);
                        self.state.timing = Timing::Spacing(1.0);
                        self.refocus = true;
                    }
                }
            });
            ui.horizontal(|ui| {
                ui.add(egui::TextEdit::singleline(&mut self.path_file).desired_width(140.0));
                if ui.button("load").clicked() {
                    match crate::core::path::PathFile::load(std::path::Path::new(&self.path_file)) {
                        Ok(path) => {
                            self.state.replace_points(path.points().iter().map(|p| p.position).collect(), now);
                            self.refocus = true;
                            self.error = None;
                        }
                        Err(e) => self.error = Some(e.to_string()),
                    }
                }
                if ui.button("save").clicked() {
                    let saved = self.state.path().map_err(|e| e.to_string()).and_then(|p| {
                        crate::core::path::PathFile::save(&p, std::path::Path::new(&self.path_file))
                            .map_err(|e| e.to_string())
                    });
                    match saved {
                        Ok(()) => self.status = format!("path saved to {}", self.path_file),
                        Err(e) => self.error = Some(e),
                    }
                }
            });
            ui.horizontal(|ui| {
                ui.label("planner");
                for m in Method::ALL {
                    if ui.selectable_label(self.method == m, m.name()).clicked() && self.method != m {
                        self.method = m;
                        self.state.mark_dirty(now);
                    }
                }
            });
            ui.horizontal(|ui| {
                if ui.button("undo").clicked() {
                    self.state.undo(now);
                }
                if ui.button("redo").clicked() {
                    self.state.redo(now);
                }
                if ui.button("frame all").clicked() {
                    self.frame_all();
                }
            });
            ui.separator();
            let duration = self.fitted.as_ref().map_or(0.0, |f| f.walk.duration_s());
            ui.horizontal(|ui| {
                if ui.button(if self.state.playing { "pause" } else { "play" }).clicked() {
                    self.state.playing = !self.state.playing;
                }
                ui.checkbox(&mut self.state.looping, "loop");
            });
            ui.add(egui::Slider::new(&mut self.state.time_s, 0.0..=duration.max(0.01)).text("time (s)"));
            ui.add(egui::Slider::new(&mut self.state.playback_speed, 0.1..=3.0).text("speed"));
            ui.separator();
            let l = &mut self.state.layers;
            ui.checkbox(&mut l.mesh, "character");
            ui.checkbox(&mut l.skeleton, "skeleton");
            ui.checkbox(&mut l.footprints, "footprints");
            ui.checkbox(&mut l.path, "path");
            ui.checkbox(&mut l.root_path, "plan root path");
            ui.checkbox(&mut self.follow, "follow the character");
            ui.separator();
            if let Some(f) = &self.fitted {
                let (p, w) = (&f.plan_metrics, &f.walk_metrics);
                ui.label(format!("{}: {} steps, planned in {:.1} ms", p.method, p.steps, p.runtime_ms));
                ui.label(format!("path error {:.2} m mean, {:.2} m max", p.mean_path_error_m, p.max_path_error_m));
                ui.label(format!(
                    "heading error {:.0}°, reached {:.0}%",
                    p.mean_heading_error_deg,
                    100.0 * p.reached_fraction
                ));
                ui.label(format!("foot skate {:.2} mm/frame", w.foot_skate_mm_per_frame));
                for warning in &p.warnings {
                    ui.colored_label(egui::Color32::from_rgb(190, 110, 20), warning);
                }
            }
            if let (Some(f), Some(k)) = (&self.fitted, self.hovered) {
                ui.separator();
                for line in AppState::footprint_info(&f.plan, k) {
                    ui.label(line);
                }
                ui.label("double-click a footprint to orbit around it");
            }
            ui.separator();
            ui.horizontal(|ui| {
                if ui.button("screenshot (out/view.png)").clicked() {
                    self.screenshot_wanted = Some("out/view.png".into());
                }
            });
            ui.horizontal(|ui| {
                if ui.button("export GLB (out/walk.glb)").clicked() {
                    self.export(false);
                }
                if ui.button("BVH (out/walk.bvh)").clicked() {
                    self.export(true);
                }
            });
            egui::CollapsingHeader::new("bone map").show(ui, |ui| {
                let nodes = &self.inputs.character.nodes;
                for role in crate::core::retarget::Role::ALL {
                    match self.inputs.map.get(role).and_then(|j| nodes.get(j)) {
                        Some(node) => ui.label(format!("{role:?}: {}", node.name)),
                        None => ui.colored_label(egui::Color32::from_rgb(190, 110, 20), format!("{role:?}: unmapped")),
                    };
                }
            });
        });
    }

    /// Writes the current walk as GLB on the character, or as BVH on the captures' skeleton, under `out/`.
    fn export(&mut self, bvh: bool) {
        let Some(f) = &self.fitted else {
            self.error = Some("nothing to export yet: draw a path first".into());
            return;
        };
        let result = if bvh {
            let file = std::path::Path::new("out/walk.bvh");
            crate::core::export::stitch_skeleton(&self.inputs.library, &f.plan, 60.0, 0.25)
                .and_then(|w| crate::core::export::write_bvh(&w, file))
                .map(|()| file)
        } else {
            let file = std::path::Path::new("out/walk.glb");
            crate::core::export::write_glb(&self.inputs.character, &f.walk, file).map(|()| file)
        };
        match result {
            Ok(file) => {
                self.status = format!("walk written to {}", file.display());
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// A click on a footprint shows its step; a second one within 0.4 s orbits the camera around it.
    fn click_footprint(&mut self, k: usize, now: f64) {
        let Some(print) = self.fitted.as_ref().and_then(|f| f.plan.footprints().get(k).copied()) else { return };
        let double = self.last_click.is_some_and(|(t, at)| now - t < 0.4 && at.distance(self.cursor) < 8.0);
        self.hovered = Some(k);
        if double {
            self.camera.target = Vec3::new(print.position.x, 0.0, print.position.y);
            self.follow = false;
            self.last_click = None;
        } else {
            self.last_click = Some((now, self.cursor));
        }
    }

    fn footprint_at(&self, cursor: Vec2) -> Option<usize> {
        let (f, g) = (self.fitted.as_ref()?, self.ground_at(cursor)?);
        AppState::pick_footprint(&f.plan, g, 0.12)
    }

    fn handle_mouse(&mut self, event: &WindowEvent) {
        let now = self.now();
        match event {
            WindowEvent::CursorMoved { position, .. } => {
                let p = Vec2::new(position.x as f32, position.y as f32);
                let delta = p - self.cursor;
                self.cursor = p;
                if let Some(k) = self.footprint_at(p) {
                    self.hovered = Some(k);
                }
                if let Some(i) = self.dragging_point {
                    if let Some(g) = self.ground_at(p) {
                        self.state.drag_to(i, g, now);
                        self.drag_moved = true;
                    }
                } else if self.buttons[0] && !self.shift {
                    self.camera.orbit(-delta.x * 0.008, delta.y * 0.008);
                    self.drag_moved |= (p - self.press_at).length() > 3.0;
                } else if self.buttons[1] || self.buttons[2] || (self.buttons[0] && self.shift) {
                    self.camera.pan(delta, self.size().y);
                    self.drag_moved = true;
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let index = match button {
                    MouseButton::Left => 0,
                    MouseButton::Right => 1,
                    MouseButton::Middle => 2,
                    _ => return,
                };
                let pressed = *state == ElementState::Pressed;
                self.buttons[index] = pressed;
                let ground = self.ground_at(self.cursor);
                let picked = ground.and_then(|g| self.state.pick_point(g, 0.03 * self.camera.distance_m));
                if pressed {
                    self.press_at = self.cursor;
                    self.drag_moved = false;
                    if index == 0
                        && let Some(i) = picked
                    {
                        self.state.begin_drag(i, now);
                        self.dragging_point = Some(i);
                    }
                    if index == 1
                        && let Some(i) = picked
                    {
                        self.state.delete_point(i, now);
                    }
                } else if index == 0
                    && self.dragging_point.take().is_none()
                    && !self.drag_moved
                    && let Some(g) = ground
                {
                    // A click on a footprint is about that step; anywhere else on the ground it adds a point.
                    if let Some(k) = self.footprint_at(self.cursor) {
                        self.click_footprint(k, now);
                    } else if self.ctrl {
                        self.state.insert_point(g, now)
                    } else {
                        self.state.add_point(g, now)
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
                if let Some(g) = self.ground_at(self.cursor) {
                    let towards = Vec3::new(g.x, 0.0, g.y) - self.camera.target;
                    self.camera.target += towards * (1.0 - factor);
                }
                self.camera.zoom(factor);
            }
            _ => {}
        }
    }

    fn handle_key(&mut self, key: &Key, pressed: bool) {
        if !pressed {
            return;
        }
        let now = self.now();
        let step = 1.0 / 60.0;
        match key {
            Key::Named(NamedKey::Space) => self.state.playing = !self.state.playing,
            Key::Named(NamedKey::ArrowRight) => self.state.time_s += step,
            Key::Named(NamedKey::ArrowLeft) => self.state.time_s = (self.state.time_s - step).max(0.0),
            Key::Named(NamedKey::Delete) | Key::Named(NamedKey::Backspace) => {
                if let Some(i) = self.state.selected {
                    self.state.delete_point(i, now);
                }
            }
            Key::Character(c) if c.eq_ignore_ascii_case("f") => self.frame_all(),
            Key::Character(c) if self.ctrl && c.eq_ignore_ascii_case("z") => {
                self.state.undo(now);
            }
            Key::Character(c) if self.ctrl && c.eq_ignore_ascii_case("y") => {
                self.state.redo(now);
            }
            _ => {}
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let now = self.now();
        let dt = self.last_frame.elapsed().as_secs_f32().min(0.1);
        self.last_frame = Instant::now();
        if self.state.refit_due(now) && self.pending.is_none() {
            self.state.start_refit();
            self.pending = Some(refit(&self.inputs, &self.state, self.method));
        }
        if let Some(rx) = &self.pending
            && let Ok(result) = rx.try_recv()
        {
            self.pending = None;
            match result {
                Ok(f) => {
                    let first = self.fitted.is_none();
                    self.status = format!("{} steps, {:.1} s walk", f.plan.steps.len(), f.walk.duration_s());
                    self.error = None;
                    self.fitted = Some(f);
                    if first || std::mem::take(&mut self.refocus) {
                        self.frame_all();
                    }
                }
                Err(e) => self.error = Some(e),
            }
        }
        let duration = self.fitted.as_ref().map_or(0.0, |f| f.walk.duration_s());
        self.state.advance(dt, duration);
        self.state.time_s = self.state.time_s.clamp(0.0, duration.max(0.0));
        if self.inputs.script.first().is_some_and(|c| c == "quit") {
            event_loop.exit();
            return;
        }
        self.run_script_step();
        if self.follow
            && let Some(f) = &self.fitted
        {
            let world = self
                .inputs
                .character
                .world_from_nodes(&f.walk.poses[f.walk.frame_at(self.state.time_s)], f.walk.world_from_model);
            let hips = world[f.walk.legs[0][0]].w_axis.truncate();
            self.camera.target = self.camera.target.lerp(Vec3::new(hips.x, 0.9, hips.z), 0.2);
        }
        if let Some(file) = self.screenshot_wanted.take()
            && let Err(e) = self.screenshot(&file)
        {
            self.error = Some(e);
        }
        let scene = self.scene();
        let Some(gpu) = &mut self.gpu else { return };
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
        let egui_ctx = self.egui.clone();
        // The panel borrows the viewer whole, so the GPU steps out for it.
        let mut this = self.gpu.take();
        let mut output = egui_ctx.run_ui(input, |ui| self.ui(ui));
        std::mem::swap(&mut self.gpu, &mut this);
        let Some(gpu) = &mut self.gpu else {
            output.textures_delta.clear();
            return;
        };
        gpu.egui_state.handle_platform_output(&gpu.window, output.platform_output);
        let jobs = egui_ctx.tessellate(output.shapes, output.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [gpu.config.width, gpu.config.height],
            pixels_per_point: output.pixels_per_point,
        };
        for (id, deltas) in &output.textures_delta.set {
            for delta in deltas {
                gpu.egui_renderer.update_texture(&gpu.ctx.device, &gpu.ctx.queue, *id, delta);
            }
        }
        let mut encoder = gpu.ctx.device.create_command_encoder(&Default::default());
        let extra = gpu.egui_renderer.update_buffers(&gpu.ctx.device, &gpu.ctx.queue, &mut encoder, &jobs, &screen);
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let mut pass = pass.forget_lifetime();
            gpu.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        gpu.ctx.queue.submit(extra.into_iter().chain([encoder.finish()]));
        for id in &output.textures_delta.free {
            gpu.egui_renderer.free_texture(id);
        }
        // Applied above; egui checks in debug builds that none is dropped unapplied.
        output.textures_delta.clear();
        gpu.window.pre_present_notify();
        gpu.ctx.queue.present(frame);
        self.frames += 1;
        if self.first_frame_s.is_none() {
            self.first_frame_s = Some(now);
            eprintln!("first frame after {:.0} ms on {}", now * 1e3, gpu.ctx.describe());
        }
        if self.frames.is_multiple_of(300) {
            eprintln!("{} frames, {:.1} fps overall", self.frames, self.frames as f64 / now.max(1e-3));
        }
        gpu.window.request_redraw();
    }
}

impl ApplicationHandler for Viewer {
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
        let renderer = Renderer::new(&ctx, format);
        let egui_state = egui_winit::State::new(
            self.egui.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        let egui_renderer = egui_wgpu::Renderer::new(&ctx.device, format, egui_wgpu::RendererOptions::PREDICTABLE);
        self.gpu = Some(Gpu { window, ctx, surface, config, renderer, egui_state, egui_renderer, shots: None });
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
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::KeyboardInput { event, .. } if !consumed => {
                self.handle_key(&event.logical_key, event.state == ElementState::Pressed)
            }
            _ if !consumed => self.handle_mouse(&event),
            _ => {}
        }
    }
}

/// Opens the window and runs until it is closed (or the script says `quit`).
pub fn run(inputs: ViewerInputs) -> Result<(), Error> {
    let event_loop = EventLoop::new().map_err(|e| Error::Io {
        path: "display".into(),
        message: format!("cannot open the display: {e} (no X11 or Wayland? try xvfb-run, or `footfall render`)"),
        is_input: false,
    })?;
    let mut viewer = Viewer::new(inputs);
    event_loop.run_app(&mut viewer).map_err(|e| Error::Io {
        path: "display".into(),
        message: format!("the window's event loop failed: {e}"),
        is_input: false,
    })
}
