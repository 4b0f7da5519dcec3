//! The panel's section for what the path asks: facings, the start and goal stances, keep-out regions and stones.

use super::*;

impl Viewer {
    /// The tools that draw what the path asks, a summary of it, and the selected thing's values.
    pub(super) fn constraints_ui(&mut self, ui: &mut egui::Ui) {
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
        let c = &s.asks;
        let facings = (0..s.point_count()).filter(|&i| s.facing(i).is_some()).count();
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
        let mut walks_on = s.asks.ends_under_way;
        let hint = if s.asks.stance.is_some() {
            "a walk that ends in a goal stance stops there"
        } else {
            "the walk goes on past the last point (a clip cut from a longer walk) instead of stopping"
        };
        let toggle =
            ui.add_enabled(s.asks.stance.is_none(), egui::Checkbox::new(&mut walks_on, "walk on past the end"));
        if toggle.on_hover_text(hint).on_disabled_hover_text(hint).changed() {
            s.set_ends_under_way(walks_on, now);
        }
        ui.horizontal(|ui| {
            let (mut asked, mut spm) = (s.asks.cadence_hz.is_some(), s.asks.cadence_hz.map_or(170.0, |hz| 60.0 * hz));
            let tip = "how often the feet land, steps a minute: each step is timed to it (a walk about 110, a run \
                       150-200); unticked, the steps' own rhythm at the path's speed";
            let ticked = ui.checkbox(&mut asked, "cadence").on_hover_text(tip).changed();
            let value = egui::DragValue::new(&mut spm).range(30.0..=300.0).speed(1.0).suffix(" steps/min");
            let dragged = ui.add_enabled(asked, value).changed();
            if ticked || dragged {
                s.set_cadence(asked.then_some(spm / 60.0), now);
            }
        });
        let item = s.item.or(s.tool.end().filter(|&end| s.stance(end).is_some()).map(End::item));
        match (s.tool, item, s.selected) {
            (Tool::Points, _, Some(i)) if i < s.point_count() => {
                ui.horizontal_wrapped(|ui| {
                    ui.label(format!("point {i} faces"));
                    match s.facing(i) {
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
                            let mut under_way = s.asks.under_way;
                            let hint = "handed over mid-stride: the first step may be joined part-way";
                            if ui.checkbox(&mut under_way, "under way").on_hover_text(hint).changed() {
                                s.set_under_way(under_way, now);
                            }
                            if s.asks.under_way {
                                ui.label("in the air");
                                for (side, name) in
                                    [(None, "either"), (Some(Side::Left), "left"), (Some(Side::Right), "right")]
                                {
                                    if ui.selectable_label(s.asks.swinging == side, name).clicked() {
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
                if let Some(region) = s.asks.keep_out.get(i).cloned() {
                    ui.horizontal_wrapped(|ui| {
                        ui.label(format!("keep-out {i}"));
                        match region {
                            crate::planning::path::Region::Circle { mut radius_m, .. } => {
                                ui.label("radius");
                                let r = egui::DragValue::new(&mut radius_m)
                                    .range(crate::app::state::MIN_RADIUS_M..=5.0)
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
                if let Some(stone) = s.asks.stones.get(i).copied() {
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
}
