//! The viewer's egui interface: the side panel (path, library, character, fit, playback, output) and the labels
//! drawn over the scene. Both the window and the headless full-UI frame run it.

use egui::{Color32, Pos2, Stroke};
use glam::Vec3;

use super::sources::short_name;
use super::state::{AppState, End, Item, Timing, Tool};
use super::viewer::{DialogKind, PANEL_WIDTH_PX, SaveKind, Viewer};
use crate::motion::feet::Side;
use crate::motion::library::Library;
use crate::planning::Method;

/// How narrow and how wide the side panel may be dragged, points.
const PANEL_RANGE_PX: std::ops::RangeInclusive<f32> = 220.0..=560.0;
const HELP: &[&str] = &[
    "left click on the ground: add a point (ctrl: insert)",
    "drag a point: move it; right click or Delete: remove",
    "left drag: orbit; right/middle or shift+left: pan",
    "wheel: zoom to the cursor; F: frame all",
    "Space: play/pause; ← →: one frame",
    "ctrl+Z / ctrl+Y: undo / redo",
    "drag the arrow at the selected point: the way it faces; right click its tip: along travel again",
    "keys 1-6: points, stance, circle, rectangle, stone, start tools; Esc: points",
    "stance, start: click to place it, drag to turn it; circle: click the centre, drag the radius",
    "rectangle: drag corner to corner; stone: click for the next one",
    "with a tool: drag what it made to move it; right click or Delete: remove it",
    "click a footprint: its step; double click: orbit it",
    "drag this panel's right edge: widen it",
    "drop BVH files or folders, a glTF/GLB character or a path JSON onto the window to open them",
];
const WARN: Color32 = Color32::from_rgb(190, 110, 20);
const ERROR: Color32 = Color32::from_rgb(200, 40, 40);

/// Sets up a context the viewer draws with: the light theme, which sits well beside the light ground.
pub fn setup(ctx: &egui::Context) {
    ctx.set_theme(egui::Theme::Light);
}

impl Viewer {
    /// Lays out the whole interface for one frame.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ppp = ui.ctx().pixels_per_point();
        let panel = egui::Panel::left("controls")
            .default_size(PANEL_WIDTH_PX)
            .size_range(PANEL_RANGE_PX)
            .resizable(true)
            .show(ui, |ui| {
                ui.heading("footfall");
                if self.state.point_count() < 2 {
                    ui.label("click on the ground to add control points (two at least)");
                } else {
                    ui.label(&self.status);
                }
                if let Some(e) = &self.error {
                    ui.colored_label(ERROR, e);
                }
                let hovering: Vec<String> = ui.ctx().input(|i| {
                    i.raw
                        .hovered_files
                        .iter()
                        .filter_map(|f| f.path.as_deref())
                        .map(|p| p.display().to_string())
                        .collect()
                });
                if !hovering.is_empty() {
                    ui.colored_label(WARN, format!("drop to open {}", hovering.join(", ")));
                }
                let only = self.only_section.take();
                let section = |name: &str, open: bool| {
                    let header = egui::CollapsingHeader::new(name.to_string()).default_open(open);
                    match &only {
                        Some(o) => header.open(Some(o == name)),
                        None => header,
                    }
                };
                egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
                    section("path", true).show(ui, |ui| self.path_ui(ui));
                    section("where to step", true).show(ui, |ui| self.constraints_ui(ui));
                    section("fit", true).show(ui, |ui| self.fit_ui(ui));
                    section("playback and layers", true).show(ui, |ui| self.playback_ui(ui));
                    section("library", true).show(ui, |ui| self.library_ui(ui));
                    section("character", false).show(ui, |ui| self.character_ui(ui));
                    section("output", false).show(ui, |ui| self.output_ui(ui));
                    section("mouse and keys", false).show(ui, |ui| {
                        for line in HELP {
                            ui.label(*line);
                        }
                    });
                });
            });
        self.set_panel_px(panel.response.rect.width() * ppp);
        self.scene_labels(ui);
    }

    fn path_ui(&mut self, ui: &mut egui::Ui) {
        let now = self.now();
        let s = &mut self.state;
        ui.label(format!("{} control points, {:.1} s", s.point_count(), s.times_s().last().copied().unwrap_or(0.0)));
        let mode = match s.timing() {
            Timing::Spacing(_) => 0,
            Timing::Speed(_) => 1,
            Timing::PerPoint => 2,
        };
        let mut chosen = mode;
        ui.horizontal(|ui| {
            ui.selectable_value(&mut chosen, 0, "spacing");
            ui.selectable_value(&mut chosen, 1, "speed");
            ui.selectable_value(&mut chosen, 2, "per point");
        });
        if chosen != mode {
            let timing = match chosen {
                0 => Timing::Spacing(1.0),
                1 => Timing::Speed(1.2),
                _ => Timing::PerPoint,
            };
            s.set_timing(timing, now);
        }
        match s.timing() {
            Timing::Spacing(mut v) => {
                if ui.add(egui::Slider::new(&mut v, 0.3..=3.0).text("s apart")).changed() {
                    s.set_timing(Timing::Spacing(v), now);
                }
            }
            Timing::Speed(mut v) => {
                if ui.add(egui::Slider::new(&mut v, 0.2..=5.0).text("m/s")).changed() {
                    s.set_timing(Timing::Speed(v), now);
                }
            }
            Timing::PerPoint => match s.selected.filter(|&i| i > 0 && i < s.point_count()) {
                Some(i) => {
                    let mut gap = s.gap_s(i);
                    let t = s.times_s()[i];
                    ui.horizontal(|ui| {
                        ui.label(format!("point {i} at {t:.2} s, after"));
                        if ui.add(egui::DragValue::new(&mut gap).range(0.05..=10.0).speed(0.02).suffix(" s")).changed()
                        {
                            s.set_gap(i, gap, now);
                        }
                    });
                }
                None => {
                    ui.label("select a point (not the first) to set its time");
                }
            },
        }
        ui.horizontal_wrapped(|ui| {
            for name in crate::planning::path::all_builtin_names() {
                if ui.button(name).clicked()
                    && let Some(path) = crate::planning::path::PathFile::builtin(name)
                {
                    self.replace_path(&path, now);
                }
            }
        });
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.path_file).desired_width(100.0));
            if ui.button("load").clicked() {
                self.load_path_file();
            }
            if ui.button("save").clicked() {
                self.save_path_file();
            }
            if ui.button("…").on_hover_text("choose a path file").clicked() {
                self.open_dialog(DialogKind::PathFile);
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
    }

    fn fit_ui(&mut self, ui: &mut egui::Ui) {
        let now = self.now();
        ui.horizontal(|ui| {
            ui.label("planner");
            for &m in Method::all() {
                if ui.selectable_label(self.method == m, m.name()).clicked() && self.method != m {
                    self.method = m;
                    self.state.mark_dirty(now);
                }
            }
            if self.refitting() {
                ui.spinner();
            }
        });
        let Some(f) = &self.fitted else { return };
        let (p, w) = (&f.plan_metrics, &f.walk_metrics);
        ui.label(format!("{}: {} steps, planned in {:.1} ms", p.method, p.steps, p.runtime_ms));
        let [walking, running] = crate::planning::gait::gait_counts(&f.plan, &f.library);
        if running > 0 {
            // Only where the walk runs: a walk's panel reads as before.
            let changes = crate::planning::gait::gait_changes(&f.plan, &f.library);
            ui.label(format!("steps walked {walking}, run {running}; {changes} gait change(s)"));
        }
        ui.label(format!("path error {:.2} m mean, {:.2} m max", p.mean_path_error_m, p.max_path_error_m));
        ui.label(format!("heading error {:.0}°, reached {:.0}%", p.mean_heading_error_deg, 100.0 * p.reached_fraction));
        match w {
            Some(w) => ui.label(format!("foot skate {:.2} mm/frame", w.foot_skate_mm_per_frame)),
            None if self.refitting() => ui.weak("foot skate: measuring…"),
            None => ui.weak("foot skate: not measured (the refit stopped)"),
        };
        for warning in &p.warnings {
            ui.colored_label(WARN, warning.to_string());
        }
        if let Some(k) = self.hovered {
            ui.separator();
            for line in AppState::footprint_info(&f.plan, k) {
                ui.label(line);
            }
            ui.weak("double-click a footprint to orbit around it");
        }
    }

    fn playback_ui(&mut self, ui: &mut egui::Ui) {
        let duration = self.duration_s();
        let p = self.state.playback_mut();
        ui.horizontal(|ui| {
            if ui.button(if p.is_playing() { "pause" } else { "play" }).clicked() {
                p.toggle();
            }
            if ui.button("<").on_hover_text("one frame back (←)").clicked() {
                p.step(-1.0 / 60.0);
            }
            if ui.button(">").on_hover_text("one frame on (→)").clicked() {
                p.step(1.0 / 60.0);
            }
            let mut looping = p.looping();
            ui.checkbox(&mut looping, "loop");
            p.set_looping(looping);
        });
        // The sliders edit copies: the values go back through playback, which refuses what it cannot play.
        let (mut time_s, mut speed) = (p.time_s(), p.speed());
        ui.add(egui::Slider::new(&mut time_s, 0.0..=duration.max(0.01)).fixed_decimals(2).text("time (s)"));
        ui.add(egui::Slider::new(&mut speed, 0.1..=3.0).text("speed"));
        p.seek(time_s);
        p.set_speed(speed);
        let l = &mut self.state.layers;
        egui::Grid::new("layers").num_columns(2).show(ui, |ui| {
            ui.checkbox(&mut l.mesh, "character");
            ui.checkbox(&mut l.skeleton, "skeleton");
            ui.end_row();
            ui.checkbox(&mut l.footprints, "footprints");
            ui.checkbox(&mut l.path, "path");
            ui.end_row();
            ui.checkbox(&mut l.root_path, "root path");
            ui.checkbox(&mut self.step_numbers, "step numbers");
            ui.end_row();
            ui.checkbox(&mut l.constraints, "where to step")
                .on_hover_text("keep-out ground, stones, the goal stance and facing arrows");
            ui.end_row();
        });
        ui.checkbox(&mut self.follow, "follow the character");
    }

    /// Step numbers beside the footprints, over the scene.
    fn scene_labels(&self, ui: &egui::Ui) {
        let Some(f) = self.fitted.as_ref().filter(|_| self.step_numbers && self.state.layers.footprints) else {
            return;
        };
        let painter = ui.ctx().layer_painter(egui::LayerId::background());
        for (k, print) in f.plan.footprints().iter().enumerate() {
            let Some(at) = self.screen_of(Vec3::new(print.position.x, 0.0, print.position.y)) else { continue };
            if at.x < self.panel_px {
                continue;
            }
            painter.text(
                Pos2::new(at.x + 6.0, at.y - 6.0),
                egui::Align2::LEFT_BOTTOM,
                k.to_string(),
                egui::FontId::proportional(12.0),
                Color32::from_rgb(30, 30, 40),
            );
        }
    }
}

mod asks;
mod sources;
