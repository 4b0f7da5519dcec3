//! The panel's sections for where the walk comes from and goes: the library, the character and the outputs.

use super::*;

impl Viewer {
    pub(super) fn library_ui(&mut self, ui: &mut egui::Ui) {
        let mut changed = false;
        ui.horizontal_wrapped(|ui| {
            for (name, _, on) in &mut self.setup.datasets {
                changed |= ui.checkbox(on, name.as_str()).changed();
            }
        });
        if !self.setup.running.is_empty() {
            let tip = format!(
                "running and dashing captures: ticked by themselves once the path runs past {} m/s",
                crate::planning::gait::RUN_FROM_MPS
            );
            ui.horizontal_wrapped(|ui| {
                ui.label("running");
                for i in 0..self.setup.running.len() {
                    let (name, on) = (self.setup.running[i].0.clone(), self.setup.running[i].2);
                    let mut ticked = on;
                    if ui.checkbox(&mut ticked, name).on_hover_text(&tip).changed() {
                        self.setup.set_running_chosen(i, ticked);
                        changed = true;
                    }
                }
            });
        }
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
        // Wrapped: the line grows with the build time appended after a rebuild, and a panel widened by it would move
        // the picture beside it.
        ui.horizontal_wrapped(|ui| {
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

    pub(super) fn character_ui(&mut self, ui: &mut egui::Ui) {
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

    pub(super) fn output_ui(&mut self, ui: &mut egui::Ui) {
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
