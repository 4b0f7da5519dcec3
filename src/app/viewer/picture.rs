//! What the viewer shows: the viewport and the side panel beside it, framing, picking on the ground, and the scene
//! with the edit marks over it.

use super::*;

impl Viewer {
    /// Points the camera at everything drawn.
    pub fn frame_all(&mut self) {
        let mut points: Vec<Vec3> = self.state.points().iter().map(|p| Vec3::new(p.x, 0.0, p.y)).collect();
        let mut marks = Scene::default();
        draw_constraints(&mut marks, &self.state.asks, &[], None);
        points.extend(marks.points());
        if let Some(f) = &self.fitted {
            points.extend(f.plan.footprints().iter().map(|p| Vec3::new(p.position.x, 0.0, p.position.y)));
        }
        points.push(Vec3::new(0.0, 1.6, 0.0) + points.first().copied().unwrap_or(Vec3::ZERO));
        // Frame into the part of the window beside the panel: fit the narrower view, then shift the lens over.
        self.camera.shift_ndc_x = 0.0;
        self.camera.frame_all(&points, self.free_px() / self.size_px.y.max(1.0));
        self.fit_lens();
    }

    /// Viewport size, px.
    pub fn size_px(&self) -> Vec2 {
        self.size_px
    }

    /// Width of the side panel as last laid out, px.
    pub fn panel_px(&self) -> f32 {
        self.panel_px
    }

    /// Sets the viewport size, px, keeping the picture beside the panel.
    pub fn set_viewport(&mut self, size_px: Vec2) {
        if size_px != self.size_px {
            self.size_px = size_px;
            self.fit_lens();
        }
    }

    /// Takes the panel's laid-out width, px: a dragged edge moves the free space, and the picture stays centred in it.
    pub(in crate::app) fn set_panel_px(&mut self, panel_px: f32) {
        if (panel_px - self.panel_px).abs() > 0.5 {
            self.panel_px = panel_px;
            self.fit_lens();
        }
    }

    /// Width of the scene beside the panel, px (never under 30 % of the window, however wide the panel).
    pub(super) fn free_px(&self) -> f32 {
        (self.size_px.x - self.panel_px).max(self.size_px.x * 0.3)
    }

    /// Keeps the picture's centre in the middle of the space beside the panel.
    pub(super) fn fit_lens(&mut self) {
        self.camera.shift_ndc_x = (self.size_px.x - self.free_px()) / self.size_px.x.max(1.0);
    }

    /// Where a cursor position (px) meets the ground.
    pub fn ground_at(&self, cursor: Vec2) -> Option<Vec2> {
        let size = self.size_px.max(Vec2::ONE);
        let ndc = Vec2::new(cursor.x / size.x * 2.0 - 1.0, 1.0 - cursor.y / size.y * 2.0);
        self.camera.ground_point(ndc, size.x / size.y)
    }

    /// Where a world point lands on screen, px, if in front of the camera.
    pub fn screen_of(&self, p: Vec3) -> Option<Vec2> {
        let size = self.size_px.max(Vec2::ONE);
        let clip = self.camera.clip_from_world(size.x / size.y) * p.extend(1.0);
        (clip.w > 1e-4).then(|| {
            let ndc = clip.truncate() / clip.w;
            Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y)
        })
    }

    /// How near the pointer a control point or handle is picked up, m: a few pixels' worth at the camera's
    /// distance.
    pub fn pick_radius_m(&self) -> f32 {
        0.03 * self.camera.distance_m
    }

    /// The footprint under a cursor position, px.
    pub fn footprint_at(&self, cursor: Vec2) -> Option<usize> {
        let (f, g) = (self.fitted.as_ref()?, self.ground_at(cursor)?);
        AppState::pick_footprint(&f.plan, g, 0.12)
    }

    /// A click on footprint `k` at `cursor` shows its step; a second one within 0.4 s orbits the camera around it.
    pub fn click_footprint(&mut self, k: usize, cursor: Vec2) {
        let now = self.now();
        let Some(print) = self.fitted.as_ref().and_then(|f| f.plan.footprints().get(k).copied()) else { return };
        let double = self.last_click.is_some_and(|(t, at)| now - t < 0.4 && at.distance(cursor) < 8.0);
        self.hovered = Some(k);
        if double {
            self.camera.target = Vec3::new(print.position.x, 0.0, print.position.y);
            self.follow = false;
            self.last_click = None;
        } else {
            self.last_click = Some((now, cursor));
        }
    }

    /// The scene at the current time. What the path asks is drawn from the edited state, not the last refit's
    /// path, so a stance or region follows the hand while the walk catches up.
    pub fn scene(&self) -> Scene {
        let mut scene = match &self.fitted {
            None => {
                let mut scene = Scene { camera: self.camera, ..Default::default() };
                scene.dots.extend(self.state.points().iter().map(|p| Dot {
                    position: Vec3::new(p.x, 0.0, p.y),
                    color: srgb(220, 30, 30, 1.0),
                    diameter_px: 9.0,
                }));
                scene
            }
            Some(f) => {
                let pose = f.walk.poses[f.walk.frame_at(self.state.playback().time_s())].clone();
                let posed = PosedCharacter { character: &f.character, pose, world_from_model: f.walk.world_from_model };
                let moment = Moment {
                    path: Some(&f.path),
                    plan: Some(&f.plan),
                    character: Some(posed),
                    time_s: self.state.playback().time_s(),
                };
                let layers = Layers { constraints: false, ..self.state.layers };
                build_scene(&moment, &layers, self.camera)
            }
        };
        if self.state.layers.constraints {
            let mut marks = Scene::default();
            let plan = self.fitted.as_ref().map(|f| &f.plan);
            draw_constraints(&mut marks, &self.state.constraints(), &self.state.points(), plan);
            self.edit_marks(&mut marks);
            // Under the path and the plan's marks, as `build_scene` draws them.
            scene.fills = marks.fills;
            scene.footprints.splice(0..0, marks.footprints);
            scene.lines.splice(0..0, marks.lines);
            scene.dots.splice(0..0, marks.dots);
        }
        if let Some(i) = self.state.selected.and_then(|i| self.state.point(i)) {
            scene.dots.push(Dot {
                position: Vec3::new(i.x, 0.0, i.y),
                color: srgb(255, 200, 40, 1.0),
                diameter_px: 14.0,
            });
        }
        if self.state.tool == Tool::Points
            && let Some(handle) = self.state.selected.and_then(|i| self.state.facing_handle(i))
        {
            // The handle to drag: solid where a facing is asked, hollow-looking grey where it follows travel.
            let asked = self.state.selected.and_then(|i| self.state.facing(i)).is_some();
            let color = if asked { crate::scene::build::facing_color() } else { srgb(120, 125, 130, 1.0) };
            scene.dots.push(Dot { position: Vec3::new(handle.x, 0.0, handle.y), color, diameter_px: 13.0 });
            if !asked {
                scene.dots.push(Dot {
                    position: Vec3::new(handle.x, 0.0, handle.y),
                    color: srgb(245, 245, 245, 1.0),
                    diameter_px: 7.0,
                });
            }
        }
        scene
    }

    /// What only editing shows: the selected point's facing arrow where it follows travel, the selected region,
    /// stone or stance outlined in the selection's yellow, and the handles the current tool drags.
    fn edit_marks(&self, marks: &mut Scene) {
        let s = &self.state;
        let yellow = srgb(255, 200, 40, 1.0);
        let ground = |p: glam::Vec2| Vec3::new(p.x, 0.0, p.y);
        if s.tool == Tool::Points
            && let Some(i) = s.selected.filter(|&i| s.facing(i).is_none())
            && let Some(p) = s.point(i)
        {
            marks.lines.extend(arrow(
                p,
                s.travel_yaw(i),
                crate::app::state::FACING_HANDLE_M,
                srgb(120, 125, 130, 0.8),
                2.0,
            ));
        }
        let c = &s.asks;
        match s.item {
            Some(Item::Region(i)) => {
                if let Some(r) = c.keep_out.get(i) {
                    marks.lines.insert(0, Polyline { points: outline(&region_shape(r)), color: yellow, width_px: 6.0 });
                    if let Region::Circle { centre, radius_m } = r {
                        let rim = *centre + glam::Vec2::new(*radius_m, 0.0);
                        marks.dots.push(Dot { position: ground(rim), color: yellow, diameter_px: 12.0 });
                    }
                }
            }
            Some(Item::Stone(i)) => {
                if let Some(stone) = c.stones.get(i) {
                    let ring =
                        FillShape::Disc { centre: stone.position, radius_m: crate::scene::build::STONE_MARK_M + 0.02 };
                    marks.lines.insert(0, Polyline { points: outline(&ring), color: yellow, width_px: 4.0 });
                }
            }
            Some(Item::Stance | Item::Start) | None => {}
        }
        for end in End::BOTH {
            let Some(stance) = s.stance(end).filter(|_| s.tool == end.tool() || s.item == Some(end.item())) else {
                continue;
            };
            let selected = s.item == Some(end.item());
            if selected {
                let ring = FillShape::Disc { centre: stance_centre(&stance), radius_m: 0.28 };
                marks.lines.insert(0, Polyline { points: outline(&ring), color: yellow, width_px: 3.0 });
            }
            let color = if selected { yellow } else { crate::scene::build::stance_color() };
            marks.dots.push(Dot { position: ground(stance_handle(&stance)), color, diameter_px: 13.0 });
        }
    }
}
