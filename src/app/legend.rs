//! `render --legend`: what the picture's colours and shapes are, in its lower right corner, drawn with egui over the
//! scene by the painter the viewer's interface uses. Only what the picture holds is listed: a keep-out region's
//! swatch on a path that has none would send a reader looking for it.

use egui::{Color32, Pos2, Rect, Stroke, Vec2 as UiVec2};
use glam::Vec3;

use super::ui_paint::{UiFrame, UiPainter};
use crate::motion::feet::Side;
use crate::motion::ground::lift;
use crate::motion::steps::Gait;
use crate::planning::path::Path;
use crate::planning::plan::Plan;
use crate::render::{GpuContext, HEADLESS_FORMAT};
use crate::scene::build::{
    Layers, PATH_LINE_S, facing_color, footprint_color, keep_out_edge, keep_out_fill, path_color, path_line,
    root_color, running_path_color, running_stretches, stance_color, stone_edge, stone_fill,
};
use crate::scene::moving::PixelRect;
use crate::scene::{Ground, Rgba, Scene};

/// How an entry's swatch is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mark {
    /// A footprint of this colour; outlined for the step under way.
    Foot(Rgba, bool),
    /// A running step's print: the forefoot alone.
    Forefoot(Rgba),
    /// A line of this colour and width, px.
    Line(Rgba, f32),
    /// A control point's dot.
    Dot(Rgba),
    /// A disc with a rim: keep-out ground, a stone.
    Disc(Rgba, Rgba),
    /// An arrow.
    Arrow(Rgba),
}

/// The entries of one picture's legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Legend {
    entries: Vec<(Mark, &'static str)>,
}

impl Legend {
    /// The legend of a picture of `path` and the `plan` along it drawn with `layers`.
    pub fn of(path: &Path, plan: Option<&Plan>, layers: &Layers) -> Self {
        let constraints = path.constraints();
        let mut entries = Vec::new();
        if layers.footprints {
            entries.push((Mark::Foot(footprint_color(Side::Left), false), "left foot"));
            entries.push((Mark::Foot(footprint_color(Side::Right), false), "right foot"));
            entries.push((Mark::Foot(footprint_color(Side::Right), true), "step under way"));
            if plan.is_some_and(|p| p.steps.iter().any(|s| s.gait == Gait::Run)) {
                entries.push((Mark::Forefoot(footprint_color(Side::Left)), "running step (forefoot)"));
            }
        }
        if layers.path {
            entries.push((Mark::Line(path_color(), 2.5), "path"));
            if !running_stretches(&path_line(path), PATH_LINE_S).is_empty() {
                entries.push((Mark::Line(running_path_color(), 2.5), "path at a run's pace"));
            }
            entries.push((Mark::Dot(path_color()), control_point_label(path)));
        }
        if layers.root_path {
            entries.push((Mark::Line(root_color(), 2.0), "pelvis track"));
        }
        if layers.constraints {
            if !constraints.keep_out.is_empty() {
                entries.push((Mark::Disc(keep_out_fill(), keep_out_edge()), "keep out"));
            }
            if !constraints.stones.is_empty() {
                entries.push((Mark::Disc(stone_fill(None), stone_edge()), "stepping stone"));
            }
            if constraints.stance.is_some() {
                entries.push((Mark::Foot(stance_color(), false), "goal stance"));
            }
            if constraints.start.is_some() {
                entries.push((Mark::Foot(stance_color(), false), "start stance"));
            }
            if constraints.facing_rad.iter().any(Option::is_some) {
                entries.push((Mark::Arrow(facing_color()), "facing asked"));
            }
        }
        Self { entries }
    }

    /// What it lists, in order.
    pub fn labels(&self) -> Vec<&'static str> {
        self.entries.iter().map(|e| e.1).collect()
    }

    /// Lays it out in `corner` of `ui`'s screen.
    fn ui(&self, ui: &mut egui::Ui, corner: egui::Align2) {
        let inset = UiVec2::new(MARGIN_PX, MARGIN_PX) * UiVec2::new(-corner.x().to_sign(), -corner.y().to_sign());
        egui::Area::new(egui::Id::unique("legend"))
            .anchor(corner, inset)
            // Pictures are drawn at a fixed clock: a fade-in would leave it half drawn.
            .fade_in(false)
            .show(ui.ctx(), |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.spacing_mut().item_spacing.y = 2.0;
                    for &(mark, label) in &self.entries {
                        ui.horizontal(|ui| {
                            let (rect, _) = ui.allocate_exact_size(UiVec2::new(24.0, 14.0), egui::Sense::hover());
                            paint(ui.painter(), rect, mark);
                            ui.label(label);
                        });
                    }
                });
            });
    }
}

/// Distance of the legend from the picture's edges, px.
const MARGIN_PX: f32 = 10.0;

/// The corners a legend may take, the first preferred where several are as clear.
const CORNERS: [egui::Align2; 4] =
    [egui::Align2::RIGHT_BOTTOM, egui::Align2::RIGHT_TOP, egui::Align2::LEFT_BOTTOM, egui::Align2::LEFT_TOP];

/// Where in `scenes` (drawn `size_px` wide and high) something a reader looks at is on screen: footprints, lines,
/// dots, and the character standing over its shadow.
fn on_screen(scenes: &[Scene], size_px: UiVec2) -> Vec<Pos2> {
    let mut points = Vec::new();
    for scene in scenes {
        let clip_from_world = scene.camera.clip_from_world(size_px.x / size_px.y);
        let mut world: Vec<Vec3> = scene.footprints.iter().map(|f| lift(f.position, 0.0)).collect();
        world.extend(scene.lines.iter().flat_map(|l| l.points.iter().copied()));
        world.extend(scene.dots.iter().map(|d| d.position));
        for shadow in &scene.shadows {
            world.extend((0..=6).map(|k| lift(shadow.center, 0.3 * k as f32)));
        }
        points.extend(world.into_iter().filter_map(|p| {
            let clip = clip_from_world * p.extend(1.0);
            (clip.w > 1e-6).then(|| {
                let ndc = clip.truncate() / clip.w;
                Pos2::new((ndc.x * 0.5 + 0.5) * size_px.x, (0.5 - ndc.y * 0.5) * size_px.y)
            })
        }));
    }
    points
}

/// The corner of a picture `size_px` wide and high where a legend `legend_px` large covers fewest of `points`.
fn clearest_corner(points: &[Pos2], legend_px: UiVec2, size_px: UiVec2) -> egui::Align2 {
    let screen = Rect::from_min_size(Pos2::ZERO, size_px);
    let covered = |corner: egui::Align2| {
        let inset = UiVec2::new(MARGIN_PX, MARGIN_PX) * UiVec2::new(-corner.x().to_sign(), -corner.y().to_sign());
        let rect = corner.anchor_size(corner.pos_in_rect(&screen) + inset, legend_px).expand(MARGIN_PX);
        points.iter().filter(|p| rect.contains(**p)).count()
    };
    CORNERS.into_iter().min_by_key(|&c| covered(c)).unwrap_or(egui::Align2::RIGHT_BOTTOM)
}

fn color(c: Rgba) -> Color32 {
    let rgba = egui::Rgba::from_rgba_unmultiplied(c[0], c[1], c[2], c[3]);
    rgba.into()
}

/// Draws `mark` in `rect`, on a tile of the ground's colour as in the picture (the pelvis track is white).
fn paint(painter: &egui::Painter, rect: Rect, mark: Mark) {
    painter.rect_filled(rect, 2.0, color(Ground::default().color));
    let c = rect.center();
    let across = |width: f32, stroke: Rgba| {
        painter.line_segment(
            [Pos2::new(rect.left() + 1.0, c.y), Pos2::new(rect.right() - 1.0, c.y)],
            Stroke::new(width, color(stroke)),
        );
    };
    match mark {
        Mark::Foot(fill, under_way) => {
            // A sole seen from above; the step under way as the footprints shader marks it: a dark outline
            // round a light rim.
            let sole = Rect::from_center_size(c, UiVec2::new(18.0, 7.0));
            if under_way {
                painter.rect_filled(sole.expand(2.5), 5.0, color([0.008, 0.008, 0.012, 1.0]));
                painter.rect_filled(sole.expand(1.5), 4.5, color([1.0, 0.85, 0.2, 1.0]));
            }
            painter.rect_filled(sole, 3.5, color(fill));
        }
        Mark::Forefoot(fill) => {
            // The front half of the sole above, as the shader draws a runner's print.
            painter.rect_filled(
                Rect::from_center_size(c + UiVec2::new(4.5, 0.0), UiVec2::new(9.0, 7.0)),
                3.5,
                color(fill),
            );
        }
        Mark::Line(stroke, width) => across(width, stroke),
        Mark::Dot(fill) => {
            across(1.0, fill);
            painter.circle_filled(c, 3.0, color(fill));
        }
        Mark::Disc(fill, edge) => {
            painter.circle(c, 5.5, color(fill), Stroke::new(1.5, color(edge)));
        }
        Mark::Arrow(stroke) => {
            let from = Pos2::new(rect.left() + 2.0, c.y);
            painter.arrow(from, UiVec2::new(rect.width() - 5.0, 0.0), Stroke::new(2.0, color(stroke)));
        }
    }
}

/// The pixels `frame`'s triangles reach in a `width` × `height` picture, each clipped to its own rectangle and
/// rounded outwards by a pixel (their anti-aliased rims): the box, its shadow and its text. `None` for nothing drawn.
fn painted_bounds(frame: &UiFrame, width: u32, height: u32) -> Option<PixelRect> {
    let mut bounds = Rect::NOTHING;
    for job in &frame.jobs {
        if let egui::epaint::Primitive::Mesh(mesh) = &job.primitive {
            let reach = mesh.vertices.iter().fold(Rect::NOTHING, |r, v| r.union(Rect::from_min_max(v.pos, v.pos)));
            bounds = bounds.union(reach.intersect(job.clip_rect));
        }
    }
    if !bounds.is_positive() {
        return None;
    }
    let ppp = frame.pixels_per_point;
    let (w, h) = (width as f32, height as f32);
    let (x0, y0) = ((bounds.min.x * ppp - 1.0).floor().clamp(0.0, w), (bounds.min.y * ppp - 1.0).floor().clamp(0.0, h));
    let (x1, y1) = ((bounds.max.x * ppp + 1.0).ceil().clamp(x0, w), (bounds.max.y * ppp + 1.0).ceil().clamp(y0, h));
    Some(PixelRect { x: x0 as u32, y: y0 as u32, width: (x1 - x0) as u32, height: (y1 - y0) as u32 })
}

/// A legend tessellated once for pictures of one size, and painted over each of them.
pub struct LegendOverlay {
    painter: UiPainter,
    frame: UiFrame,
    /// The pixels its box covers (`None`: not known, so anywhere).
    covers: Option<PixelRect>,
}

impl LegendOverlay {
    /// `legend` laid out for pictures of `width` × `height` on `ctx`'s device (in [`HEADLESS_FORMAT`]), in the
    /// corner where it hides least of what `scenes` (the pictures it goes on, or some of them) show.
    pub fn new(ctx: &GpuContext, legend: &Legend, scenes: &[Scene], width: u32, height: u32) -> Self {
        let egui = egui::Context::default();
        super::panel::setup(&egui);
        let mut painter = UiPainter::new(ctx, HEADLESS_FORMAT);
        let size_px = UiVec2::new(width as f32, height as f32);
        let input = || egui::RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, size_px)),
            time: Some(0.0),
            ..Default::default()
        };
        // The first pass sizes the text and the box; the others lay it out settled in its corner.
        let points = on_screen(scenes, size_px);
        let (mut corner, mut last) = (egui::Align2::RIGHT_BOTTOM, None);
        for pass in 0..3 {
            let mut output = egui.run_ui(input(), |ui| legend.ui(ui, corner));
            painter.update_textures(ctx, &output.textures_delta);
            // What a pass frees is free once its frame is painted: at once for the passes before the last, whose
            // frames are never painted; the last one's textures live as long as the overlay.
            if pass < 2 {
                painter.free_textures(&output.textures_delta);
            }
            // Applied; egui checks in debug builds that none is dropped unapplied.
            output.textures_delta.clear();
            if pass == 0 {
                let size = egui.memory(|m| m.area_rect(egui::Id::unique("legend"))).map_or(size_px, |r| r.size());
                corner = clearest_corner(&points, size, size_px);
            }
            let jobs = egui.tessellate(output.shapes, output.pixels_per_point);
            last = Some(UiFrame { jobs, pixels_per_point: output.pixels_per_point });
        }
        let frame = last.unwrap_or(UiFrame { jobs: Vec::new(), pixels_per_point: 1.0 });
        let covers = painted_bounds(&frame, width, height);
        Self { painter, frame, covers }
    }

    /// The pixels the legend covers, if known: a picture drawn in part ([`crate::scene::moving`]) must redraw the
    /// legend wherever its part overlaps them.
    pub fn covers(&self) -> Option<PixelRect> {
        self.covers
    }

    /// Paints the legend over `view`, `size_px` wide and high.
    pub fn paint(&mut self, ctx: &GpuContext, view: &wgpu::TextureView, size_px: (u32, u32)) {
        self.painter.paint(ctx, view, size_px, &self.frame);
    }
}

/// The control points' entry, with how far apart in time they mostly are (the median gap) where that is the
/// report's second or a resynthesised capture's half second: a drawn path of points a quarter of a second apart was
/// labelled a second apart. The built-in paths' few longer gaps (door's last, 1.1 and 1.3 s) leave it a second.
fn control_point_label(path: &Path) -> &'static str {
    let mut gaps: Vec<f32> = path.points().windows(2).map(|w| w[1].time_s - w[0].time_s).collect();
    gaps.sort_by(f32::total_cmp);
    match gaps.get(gaps.len() / 2) {
        Some(g) if (g - 1.0).abs() < 0.1 => "control point (1 s apart)",
        Some(g) if (g - 0.5).abs() < 0.05 => "control point (0.5 s apart)",
        _ => "control point",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::path::PathFile;

    #[test]
    fn a_legend_lists_what_the_picture_holds_and_nothing_else() {
        let line = PathFile::builtin("line").expect("built in");
        let plain = Legend::of(&line, None, &Layers::default());
        assert_eq!(
            plain.labels(),
            ["left foot", "right foot", "step under way", "path", "control point (1 s apart)", "pelvis track"]
        );
        let door = PathFile::builtin("door").expect("built in");
        let asks = Legend::of(&door, None, &Layers::default()).labels();
        assert!(asks.contains(&"keep out") && asks.contains(&"goal stance"), "{asks:?}");
        assert!(!asks.contains(&"stepping stone"), "door has no stones: {asks:?}");
        let stones = PathFile::builtin("stones").expect("built in");
        assert!(Legend::of(&stones, None, &Layers::default()).labels().contains(&"stepping stone"));
        let paces = PathFile::builtin("walk-run-walk").expect("built in");
        assert!(Legend::of(&paces, None, &Layers::default()).labels().contains(&"path at a run's pace"));
        assert!(!plain.labels().contains(&"path at a run's pace"), "line is walked");
        let mut run = crate::planning::plan::PlannedStep::along_x(0, Side::Right);
        let walked = Plan { method: "test".into(), path: "line".into(), steps: vec![run.clone()], settle: None };
        run.gait = Gait::Run;
        let ran = Plan { steps: vec![run], ..walked.clone() };
        assert!(Legend::of(&line, Some(&ran), &Layers::default()).labels().contains(&"running step (forefoot)"));
        assert!(!Legend::of(&line, Some(&walked), &Layers::default()).labels().contains(&"running step (forefoot)"));
        let bare = Layers { footprints: false, root_path: false, constraints: false, ..Layers::default() };
        assert_eq!(Legend::of(&door, None, &bare).labels(), ["path", "control point (1 s apart)"]);
        // Points a quarter of a second apart are not called a second apart.
        let quick = crate::planning::path::Path::new(
            "quick",
            (0..5)
                .map(|i| crate::planning::path::ControlPoint {
                    position: glam::Vec2::new(i as f32 * 0.3, 0.0),
                    time_s: i as f32 * 0.25,
                })
                .collect(),
        )
        .expect("a path");
        assert_eq!(Legend::of(&quick, None, &bare).labels(), ["path", "control point"]);
    }

    #[test]
    fn the_legend_takes_the_corner_that_hides_least() {
        let size = UiVec2::new(960.0, 540.0);
        let legend = UiVec2::new(200.0, 150.0);
        assert_eq!(clearest_corner(&[], legend, size), egui::Align2::RIGHT_BOTTOM, "bottom right where all are clear");
        let crowded_bottom_right: Vec<Pos2> = (0..20).map(|k| Pos2::new(900.0 - k as f32, 500.0)).collect();
        assert_eq!(clearest_corner(&crowded_bottom_right, legend, size), egui::Align2::RIGHT_TOP);
        let mut both_right = crowded_bottom_right.clone();
        both_right.extend((0..20).map(|k| Pos2::new(900.0 - k as f32, 40.0)));
        assert_eq!(clearest_corner(&both_right, legend, size), egui::Align2::LEFT_BOTTOM);
    }
}
