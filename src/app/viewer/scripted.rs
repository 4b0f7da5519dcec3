//! `view --script`: one scripted action a frame, as the mouse and keys would do it.

use super::*;

impl Viewer {
    /// Runs the next scripted action once background work is done; what only the window can do is returned.
    pub fn script_step(&mut self) -> Option<ScriptAction> {
        if self.busy() {
            return None;
        }
        if self.script_wait > 0 {
            self.script_wait -= 1;
            return None;
        }
        let now = self.now();
        match self.script.pop_front()? {
            ScriptCommand::Add(p) => self.state.add_point(p, now),
            ScriptCommand::Play => self.state.playback_mut().set_playing(true),
            ScriptCommand::Pause => self.state.playback_mut().set_playing(false),
            ScriptCommand::Frame => self.frame_all(),
            ScriptCommand::Camera(yaw, pitch, distance, at) => {
                let target = at.map_or(self.camera.target, |p| Vec3::new(p.x, 0.0, p.y));
                let shift = self.camera.shift_ndc_x;
                self.camera = OrbitCamera::new(target, yaw.to_radians(), pitch.to_radians(), distance);
                self.camera.shift_ndc_x = shift;
            }
            ScriptCommand::Time(t) => self.state.playback_mut().seek(t),
            ScriptCommand::Hover(k) => self.hovered = Some(k),
            ScriptCommand::Numbers => self.step_numbers = true,
            ScriptCommand::Only(name) => self.only_section = Some(name),
            // This frame is the first of the wait.
            ScriptCommand::Wait(n) => self.script_wait = n.saturating_sub(1),
            ScriptCommand::Drop(file) => self.drop_file(file),
            ScriptCommand::Path(name) => match PathFile::resolve(&name) {
                Ok(path) => self.replace_path(&path, now),
                Err(e) => self.error = Some(e.to_string()),
            },
            ScriptCommand::Tool(tool) => self.state.set_tool(tool),
            ScriptCommand::Click(p) => {
                let radius = self.pick_radius_m();
                if self.state.press(p, radius, now).is_none() {
                    self.state.add_point(p, now);
                }
            }
            ScriptCommand::Drag(from, to) => {
                let radius = self.pick_radius_m();
                if let Some(mut grab) = self.state.press(from, radius, now) {
                    self.state.drag(&mut grab, to, now);
                }
            }
            ScriptCommand::KeepOut(centre, radius_m) => self.state.add_region(Region::Circle { centre, radius_m }, now),
            ScriptCommand::Rect(a, b) => self.state.add_region(crate::app::state::rectangle(a, b), now),
            ScriptCommand::Stone(p, side) => self.state.add_stone(p, side, now),
            ScriptCommand::Stance(end, p, deg, width) => {
                let width = width.unwrap_or_else(|| self.state.stance_width_m(end));
                self.state.set_stance(end, p, deg.to_radians(), width, now);
            }
            ScriptCommand::Facing(i, deg) => self.state.set_facing(i, deg.map(f32::to_radians), now),
            ScriptCommand::Select(Pick::Point(i)) => self.state.select_point(i),
            ScriptCommand::Select(Pick::Region(i)) => self.state.select_item(Item::Region(i)),
            ScriptCommand::Select(Pick::Stone(i)) => self.state.select_item(Item::Stone(i)),
            ScriptCommand::Select(Pick::Stance(end)) => self.state.select_item(end.item()),
            ScriptCommand::Delete => self.state.delete_selected(now),
            ScriptCommand::Undo => {
                self.state.undo(now);
            }
            ScriptCommand::Redo => {
                self.state.redo(now);
            }
            ScriptCommand::Save(file) => {
                self.path_file = file.display().to_string();
                self.save_path_file();
            }
            ScriptCommand::Screenshot(file) => return Some(ScriptAction::Screenshot(file)),
            ScriptCommand::Quit => return Some(ScriptAction::Quit),
        }
        None
    }
}
