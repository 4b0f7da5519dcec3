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
                if self.state.points.len() < 2 {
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
        ui.label(format!("{} control points, {:.1} s", s.points.len(), s.times_s().last().copied().unwrap_or(0.0)));
        let mode = match s.timing {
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
        match s.timing {
            Timing::Spacing(mut v) => {
                if ui.add(egui::Slider::new(&mut v, 0.3..=3.0).text("s apart")).changed() {
                    s.set_timing(Timing::Spacing(v), now);
                }
            }
            Timing::Speed(mut v) => {
                if ui.add(egui::Slider::new(&mut v, 0.2..=2.5).text("m/s")).changed() {
                    s.set_timing(Timing::Speed(v), now);
                }
            }
            Timing::PerPoint => match s.selected.filter(|&i| i > 0 && i < s.points.len()) {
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
            for name in crate::planning::path::BUILTIN_NAMES {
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

    /// The tools that draw what the path asks, a summary of it, and the selected thing's values.
    fn constraints_ui(&mut self, ui: &mut egui::Ui) {
        let now = self.now();
        let plan = self.fitted.as_ref().map(|f| &f.plan);
        let s = &mut self.state;
        ui.horizontal_wrapped(|ui| {
            for (k, tool) in Tool::ALL.into_iter().enumerate() {
                let tip = format!("{} (key {})", tool.about(), k + 1);
                if ui.selectable_label(s.tool == tool, tool.name()).on_hover_text(tip).clicked() {
                    s.set_tool(tool);
                }
            }
        });
        ui.weak(s.tool.about());
        let c = &s.constraints;
        let facings = c.facing_rad.iter().filter(|f| f.is_some()).count();
        let plural = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        let mut summary = vec![
            plural(c.keep_out.len(), "keep-out region", "keep-out regions"),
            plural(c.stones.len(), "stone", "stones"),
            plural(facings, "facing", "facings"),
        ];
        summary.push(if c.stance.is_some() { "a goal stance".into() } else { "no stance".into() });
        if c.start.is_some() {
            summary.push("a start stance".into());
        }
        ui.label(summary.join(", "));
        if let Some(plan) = plan.filter(|_| !c.stones.is_empty()) {
            let hit = c.stones.iter().filter(|st| crate::scene::build::stone_hit(Some(plan), st)).count();
            let text = format!("{hit} of {} stones stepped on (rimmed green)", c.stones.len());
            if hit == c.stones.len() {
                ui.label(text)
            } else {
                ui.colored_label(WARN, text)
            };
        }
        let mut walks_on = s.constraints.ends_under_way;
        let hint = if s.constraints.stance.is_some() {
            "a walk that ends in a goal stance stops there"
        } else {
            "the walk goes on past the last point (a clip cut from a longer walk) instead of stopping"
        };
        let toggle =
            ui.add_enabled(s.constraints.stance.is_none(), egui::Checkbox::new(&mut walks_on, "walk on past the end"));
        if toggle.on_hover_text(hint).on_disabled_hover_text(hint).changed() {
            s.set_ends_under_way(walks_on, now);
        }
        let item = s.item.or(s.tool.end().filter(|&end| s.stance(end).is_some()).map(End::item));
        match (s.tool, item, s.selected) {
            (Tool::Points, _, Some(i)) if i < s.points.len() => {
                ui.horizontal_wrapped(|ui| {
                    ui.label(format!("point {i} faces"));
                    match s.constraints.facing_at_point(i) {
                        Some(yaw) => {
                            let mut deg = yaw.to_degrees();
                            let value = egui::DragValue::new(&mut deg).speed(1.0).suffix("°").fixed_decimals(0);
                            if ui.add(value).on_hover_text("world yaw: 0° faces +X, 90° faces −Z").changed() {
                                s.set_facing(i, Some(crate::motion::ground::wrap_angle(deg.to_radians())), now);
                            }
                            if ui.button("along travel").on_hover_text("clear the facing asked here").clicked() {
                                s.set_facing(i, None, now);
                            }
                        }
                        None => {
                            ui.weak("along travel");
                            if ui.button("set").on_hover_text("ask a facing here (then drag its arrow)").clicked() {
                                let yaw = s.travel_yaw(i);
                                s.set_facing(i, Some(yaw), now);
                            }
                        }
                    }
                });
            }
            (_, Some(Item::Stance | Item::Start), _) => {
                if let Some(end) = item.and_then(Item::end)
                    && let Some(stance) = s.stance(end)
                {
                    ui.horizontal_wrapped(|ui| {
                        ui.label(format!("{}: width", end.name()));
                        let mut width = s.stance_width_m(end);
                        let w = egui::DragValue::new(&mut width)
                            .range(crate::planning::path::MIN_STANCE_WIDTH_M..=0.8)
                            .speed(0.005)
                            .suffix(" m");
                        if ui.add(w).on_hover_text("between the ankles, centre to centre").changed() {
                            s.set_stance_width(end, width, now);
                        }
                        ui.label("facing");
                        let mut deg = stance.facing_rad.to_degrees();
                        if ui.add(egui::DragValue::new(&mut deg).speed(1.0).suffix("°").fixed_decimals(0)).changed() {
                            s.set_stance_facing(end, crate::motion::ground::wrap_angle(deg.to_radians()), now);
                        }
                    });
                    if end == End::Start {
                        ui.horizontal_wrapped(|ui| {
                            let mut under_way = s.constraints.under_way;
                            let hint = "handed over mid-stride: the first step may be joined part-way";
                            if ui.checkbox(&mut under_way, "under way").on_hover_text(hint).changed() {
                                s.set_under_way(under_way, now);
                            }
                            if s.constraints.under_way {
                                ui.label("in the air");
                                for (side, name) in
                                    [(None, "either"), (Some(Side::Left), "left"), (Some(Side::Right), "right")]
                                {
                                    if ui.selectable_label(s.constraints.swinging == side, name).clicked() {
                                        s.set_swinging(side, now);
                                    }
                                }
                            }
                        });
                    }
                    if ui.button(format!("delete {}", end.name())).clicked() {
                        s.delete_item(end.item(), now);
                    }
                }
            }
            (_, Some(Item::Region(i)), _) => {
                if let Some(region) = s.constraints.keep_out.get(i).cloned() {
                    ui.horizontal_wrapped(|ui| {
                        ui.label(format!("keep-out {i}"));
                        match region {
                            crate::planning::path::Region::Circle { mut radius_m, .. } => {
                                ui.label("radius");
                                let r = egui::DragValue::new(&mut radius_m)
                                    .range(super::state::MIN_RADIUS_M..=5.0)
                                    .speed(0.01)
                                    .suffix(" m");
                                if ui.add(r).changed() {
                                    s.set_radius(i, radius_m, now);
                                }
                            }
                            polygon => {
                                ui.weak(polygon.describe());
                            }
                        }
                        if ui.button("delete").clicked() {
                            s.delete_item(Item::Region(i), now);
                        }
                    });
                }
            }
            (_, Some(Item::Stone(i)), _) => {
                if let Some(stone) = s.constraints.stones.get(i).copied() {
                    ui.horizontal_wrapped(|ui| {
                        ui.label(format!("stone {i} for"));
                        for (side, name) in [(None, "either"), (Some(Side::Left), "left"), (Some(Side::Right), "right")]
                        {
                            if ui.selectable_label(stone.side == side, name).clicked() {
                                s.set_stone_side(i, side, now);
                            }
                        }
                        if ui.button("delete").clicked() {
                            s.delete_item(Item::Stone(i), now);
                        }
                    });
                }
            }
            (Tool::Points, _, _) => {
                ui.weak("select a point to set the way it faces");
            }
            _ => {
                ui.weak("click on the ground to add one, or on one to select it");
            }
        }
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
        ui.label(format!("path error {:.2} m mean, {:.2} m max", p.mean_path_error_m, p.max_path_error_m));
        ui.label(format!("heading error {:.0}°, reached {:.0}%", p.mean_heading_error_deg, 100.0 * p.reached_fraction));
        ui.label(format!("foot skate {:.2} mm/frame", w.foot_skate_mm_per_frame));
        for warning in &p.warnings {
            ui.colored_label(WARN, warning);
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
        let s = &mut self.state;
        ui.horizontal(|ui| {
            if ui.button(if s.playing { "pause" } else { "play" }).clicked() {
                s.playing = !s.playing;
            }
            if ui.button("<").on_hover_text("one frame back (←)").clicked() {
                s.time_s = (s.time_s - 1.0 / 60.0).max(0.0);
            }
            if ui.button(">").on_hover_text("one frame on (→)").clicked() {
                s.time_s += 1.0 / 60.0;
            }
            ui.checkbox(&mut s.looping, "loop");
        });
        ui.add(egui::Slider::new(&mut s.time_s, 0.0..=duration.max(0.01)).fixed_decimals(2).text("time (s)"));
        ui.add(egui::Slider::new(&mut s.playback_speed, 0.1..=3.0).text("speed"));
        let l = &mut s.layers;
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

    fn library_ui(&mut self, ui: &mut egui::Ui) {
        let mut changed = false;
        ui.horizontal_wrapped(|ui| {
            for (name, _, on) in &mut self.setup.datasets {
                changed |= ui.checkbox(on, name.as_str()).changed();
            }
        });
        let mut remove = None;
        for (i, extra) in self.setup.extra.iter().enumerate() {
            ui.horizontal(|ui| {
                if ui.small_button("✕").on_hover_text("remove").clicked() {
                    remove = Some(i);
                }
                ui.label(extra.display().to_string());
            });
        }
        if let Some(i) = remove {
            self.setup.extra.remove(i);
            changed = true;
        }
        if let Some(saved) = &self.setup.saved {
            ui.weak(format!("saved library {} (used while no captures are ticked)", short_name(saved)));
        }
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.bvh_field).hint_text("BVH file or folder").desired_width(64.0));
            if ui.button("add").clicked() && !self.bvh_field.trim().is_empty() {
                let path = std::path::PathBuf::from(self.bvh_field.trim());
                self.add_capture(path);
            }
            if ui.button("files…").clicked() {
                self.open_dialog(DialogKind::Captures);
            }
            if ui.button("folder…").clicked() {
                self.open_dialog(DialogKind::CaptureFolder);
            }
        });
        let o = &mut self.setup.options;
        let c = &mut o.load.contact;
        let mut slider =
            |ui: &mut egui::Ui, value: &mut f32, range: std::ops::RangeInclusive<f32>, text: &str, tip: &str| {
                changed |= ui.add(egui::Slider::new(value, range).text(text)).on_hover_text(tip).changed();
            };
        slider(
            ui,
            &mut c.speed_threshold_mps,
            0.05..=1.5,
            "contact m/s",
            "a foot slower than this may be on the ground",
        );
        slider(ui, &mut c.speed_window_s, 0.0..=0.4, "average s", "foot speed is averaged over this window");
        slider(ui, &mut c.merge_gap_s, 0.0..=0.4, "merge s", "fast blips shorter than this between contacts are noise");
        slider(ui, &mut c.height_tolerance_m, 0.01..=0.3, "height m", "a slow foot higher than this is not down");
        let st = &mut o.steps;
        slider(ui, &mut st.max_double_support_s, 0.05..=1.0, "stance s", "most time kept with both feet down");
        if ui.button("default parameters").clicked() {
            *o = crate::motion::library::BuildOptions { skip_bad: o.skip_bad, ..Default::default() };
            changed = true;
        }
        if changed {
            self.library_changed();
        }
        ui.horizontal(|ui| {
            ui.label(&self.library_summary);
            if self.rebuilding() || self.rebuild_since.is_some() {
                ui.spinner();
            }
        });
        for note in &self.library_notes {
            ui.colored_label(WARN, note);
        }
        steps_plot(ui, &self.library);
    }

    fn character_ui(&mut self, ui: &mut egui::Ui) {
        let current = self.character_file.clone();
        let mut pick = None;
        egui::ComboBox::from_id_salt("character").selected_text(short_name(&current)).show_ui(ui, |ui| {
            for file in &self.bundled_characters {
                if ui.selectable_label(*file == current, short_name(file)).clicked() && *file != current {
                    pick = Some(file.clone());
                }
            }
        });
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.character_field)
                    .hint_text("glTF or GLB file")
                    .desired_width(120.0),
            );
            if ui.button("open").clicked() && !self.character_field.trim().is_empty() {
                pick = Some(std::path::PathBuf::from(self.character_field.trim()));
            }
            if ui.button("…").on_hover_text("choose a glTF file").clicked() {
                self.open_dialog(DialogKind::Character);
            }
        });
        if let Some(file) = pick {
            self.choose_character(file);
        }
        let nodes = &self.character.nodes;
        let unmapped = crate::walk::retarget::Role::ALL.iter().filter(|r| self.map.get(**r).is_none()).count();
        egui::CollapsingHeader::new(format!("bone map ({unmapped} unmapped)")).show(ui, |ui| {
            for role in crate::walk::retarget::Role::ALL {
                match self.map.get(role).and_then(|j| nodes.get(j)) {
                    Some(node) => ui.label(format!("{role:?}: {}", node.name)),
                    None => ui.colored_label(WARN, format!("{role:?}: unmapped")),
                };
            }
        });
    }

    fn output_ui(&mut self, ui: &mut egui::Ui) {
        let mut pressed = None;
        for kind in SaveKind::ALL {
            let tip = match kind {
                SaveKind::Screenshot => "the view with this panel, as PNG",
                SaveKind::Glb => "the walk on the character, as GLB",
                SaveKind::Bvh => "the walk on the skeleton of the data set most of its steps come from, as BVH",
            };
            let action = save_button(kind);
            ui.horizontal(|ui| {
                ui.add(egui::TextEdit::singleline(&mut self.save_fields[kind.index()]).desired_width(100.0));
                if ui.button(action).on_hover_text(format!("{tip}, to the file in the field")).clicked() {
                    pressed = Some((kind, false));
                }
                if ui.button("…").on_hover_text(format!("{tip}, to a file chosen in a save dialog")).clicked() {
                    pressed = Some((kind, true));
                }
            });
        }
        match pressed {
            Some((kind, true)) => self.open_dialog(DialogKind::Save(kind)),
            Some((kind, false)) => self.save(kind),
            None => {}
        }
        if let Some((kind, file)) = &self.overwrite_asked
            && std::path::Path::new(self.save_fields[kind.index()].trim()) == file
        {
            let again = save_button(*kind);
            ui.colored_label(WARN, format!("{} exists: press {again} again to replace it", file.display()));
        }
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

/// The output section's button that writes `kind` to the file in its field.
fn save_button(kind: SaveKind) -> &'static str {
    match kind {
        SaveKind::Screenshot => "screenshot",
        SaveKind::Glb => "export GLB",
        SaveKind::Bvh => "export BVH",
    }
}

/// The library's captured steps drawn in their support foot's frame (foot at the origin, facing right): root paths
/// as lines, landings as dots, left blue and right orange.
fn steps_plot(ui: &mut egui::Ui, library: &Library) {
    let captured: Vec<_> = library.steps.iter().filter(|s| !s.mirrored).collect();
    let width = ui.available_width();
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, 110.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, Color32::from_gray(245));
    let mut lo = glam::Vec2::splat(-0.2);
    let mut hi = glam::Vec2::splat(0.2);
    for s in &captured {
        for p in s.root.iter().chain([&s.swing_end.position, &s.swing_start.position]) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
    }
    let scale = ((rect.width() - 12.0) / (hi.x - lo.x)).min((rect.height() - 12.0) / (hi.y - lo.y));
    let centre = (lo + hi) / 2.0;
    // Ground z points to the walker's right when facing +X, so it is drawn downwards.
    let to_screen = |p: glam::Vec2| rect.center() + egui::vec2((p.x - centre.x) * scale, (p.y - centre.y) * scale);
    let color = |side: Side, alpha: u8| match side {
        Side::Left => Color32::from_rgba_unmultiplied(40, 90, 200, alpha),
        Side::Right => Color32::from_rgba_unmultiplied(220, 120, 30, alpha),
    };
    for s in &captured {
        let line: Vec<Pos2> = s.root.iter().step_by(2).map(|&p| to_screen(p)).collect();
        painter.add(egui::Shape::line(line, Stroke::new(1.0, Color32::from_rgba_unmultiplied(60, 60, 60, 40))));
    }
    for s in &captured {
        painter.circle_filled(to_screen(s.swing_end.position), 2.0, color(s.swing, 200));
    }
    painter.circle_filled(to_screen(glam::Vec2::ZERO), 3.5, Color32::BLACK);
    painter.text(
        rect.left_top() + egui::vec2(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("{} steps: support foot (black), landings, roots", captured.len()),
        egui::FontId::proportional(10.0),
        Color32::from_gray(80),
    );
}
