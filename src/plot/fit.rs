//! The report's Figures 3-5: a plan over its path, seen from above.

use std::path::Path as FsPath;

use plotters::prelude::*;

use super::{draw_footprints, draw_legend, ensure_font, equal_aspect, ground_chart, plot_error, write_png};
use crate::Error;
use crate::motion::ground::dir_of;
use crate::planning::path::{Path, Region};
use crate::planning::plan::Plan;

const PLAN_BLUE: RGBColor = RGBColor(30, 80, 210);
const CONTROL_RED: RGBColor = RGBColor(220, 30, 30);
const KEEP_OUT_RED: RGBColor = RGBColor(230, 120, 110);
const STONE_GREEN: RGBColor = RGBColor(40, 160, 70);
const STANCE_VIOLET: RGBColor = RGBColor(140, 60, 200);
const START_GREY: RGBColor = RGBColor(110, 110, 110);

/// Drawn radius of a stone and of a stance foot, m: about a foot's width.
const TARGET_RADIUS_M: f32 = 0.07;

/// `region`'s outline on the figure's axes (x, −z), a circle as 48 corners.
fn outline(region: &Region) -> Vec<(f32, f32)> {
    match region {
        Region::Circle { centre, radius_m } => (0..48)
            .map(|i| {
                let a = i as f32 / 48.0 * std::f32::consts::TAU;
                (centre.x + radius_m * a.cos(), -(centre.y + radius_m * a.sin()))
            })
            .collect(),
        Region::Polygon(corners) => corners.iter().map(|c| (c.x, -c.y)).collect(),
    }
}

/// A ring of `radius_m` about `(x, z)` on the figure's axes.
fn ring(x: f32, z: f32, radius_m: f32) -> Vec<(f32, f32)> {
    (0..=24)
        .map(|i| {
            let a = i as f32 / 24.0 * std::f32::consts::TAU;
            (x + radius_m * a.cos(), -(z + radius_m * a.sin()))
        })
        .collect()
}

/// Length of the tick that shows a stance foot's facing, m.
const STANCE_TICK_M: f32 = 0.12;

/// Draws `path` in black with its control points as red dots, the plan's root path in blue and its footprints as
/// blue circles (left filled, right open, a tick towards the toes), axes in metres, `caption` on top. What the path
/// asks of the ground is drawn under them: keep-out regions filled light red, stones as green rings, the goal stance's
/// feet as violet rings and the start stance's as grey ones, each ticked towards the stance's facing.
pub fn plot_fit(path: &Path, plan: &Plan, caption: &str, file: &FsPath) -> Result<(), Error> {
    ensure_font();
    let (width, height) = (820u32, 720u32);
    let mut rgb = vec![255u8; (width * height * 3) as usize];
    // Seen from above with +Y towards the viewer: x to the right, −z up.
    let curve: Vec<(f32, f32)> = {
        let n = (path.duration_s() / 0.02).ceil() as usize;
        (0..=n).map(|i| path.at(path.start_s() + i as f32 * 0.02).position).map(|p| (p.x, -p.y)).collect()
    };
    let root: Vec<(f32, f32)> = plan.root_track().map(|r| (r.position.x, -r.position.y)).collect();
    let footprints = plan.footprints();
    let asks = path.constraints();
    let regions: Vec<Vec<(f32, f32)>> = asks.keep_out.iter().map(outline).collect();
    let stones: Vec<Vec<(f32, f32)>> =
        asks.stones.iter().map(|s| ring(s.position.x, s.position.y, TARGET_RADIUS_M)).collect();
    // A ring alone does not say which way a stance faces: a tick out of each points its toes' way.
    let rings_of = |stance: &Option<crate::planning::path::Stance>| -> Vec<Vec<(f32, f32)>> {
        stance
            .iter()
            .flat_map(|s| {
                let toes = dir_of(s.facing_rad);
                [s.left, s.right].into_iter().flat_map(move |f| {
                    let (a, b) = (f + toes * TARGET_RADIUS_M, f + toes * (TARGET_RADIUS_M + STANCE_TICK_M));
                    [ring(f.x, f.y, TARGET_RADIUS_M), vec![(a.x, -a.y), (b.x, -b.y)]]
                })
            })
            .collect()
    };
    let (stance, start) = (rings_of(&asks.stance), rings_of(&asks.start));
    let mut bounds = (f32::INFINITY, f32::NEG_INFINITY, f32::INFINITY, f32::NEG_INFINITY);
    for &(x, y) in curve
        .iter()
        .chain(&root)
        .chain(footprints.iter().map(|f| (f.position.x, -f.position.y)).collect::<Vec<_>>().iter())
        .chain(regions.iter().chain(&stones).chain(&stance).chain(&start).flatten())
    {
        bounds = (bounds.0.min(x), bounds.1.max(x), bounds.2.min(y), bounds.3.max(y));
    }
    let bounds = equal_aspect(bounds, 0.4, (width - 32 - 56) as f32, (height - 32 - 44 - 30) as f32);
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        area.fill(&WHITE).map_err(|e| plot_error(file, e))?;
        let mut chart = ground_chart(&area, caption, 18, bounds, ("x (m)", "−z (m)"), file)?;
        if !regions.is_empty() {
            chart
                .draw_series(regions.iter().map(|r| Polygon::new(r.clone(), KEEP_OUT_RED.mix(0.45).filled())))
                .map_err(|e| plot_error(file, e))?
                .label("keep-out ground")
                .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], KEEP_OUT_RED.mix(0.45).filled()));
        }
        for (rings, colour, label) in [
            (&stones, STONE_GREEN, "stones, in order"),
            (&stance, STANCE_VIOLET, "goal stance"),
            (&start, START_GREY, "start stance"),
        ] {
            if rings.is_empty() {
                continue;
            }
            chart
                .draw_series(rings.iter().map(|r| PathElement::new(r.clone(), colour.stroke_width(2))))
                .map_err(|e| plot_error(file, e))?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 9, y), 5, colour.stroke_width(2)));
        }
        chart
            .draw_series(LineSeries::new(curve, BLACK.stroke_width(2)))
            .map_err(|e| plot_error(file, e))?
            .label("path")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2)));
        chart
            .draw_series(
                path.points().iter().map(|p| Circle::new((p.position.x, -p.position.y), 4, CONTROL_RED.filled())),
            )
            .map_err(|e| plot_error(file, e))?
            .label("control points, 1 per time step")
            .legend(|(x, y)| Circle::new((x + 9, y), 4, CONTROL_RED.filled()));
        chart
            .draw_series(LineSeries::new(root, PLAN_BLUE.mix(0.8).stroke_width(2)))
            .map_err(|e| plot_error(file, e))?
            .label("fitted root path")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], PLAN_BLUE.stroke_width(2)));
        draw_footprints(&mut chart, &footprints, PLAN_BLUE, 5, "", file)?;
        draw_legend(&mut chart, file)?;
        area.present().map_err(|e| plot_error(file, e))?;
    }
    write_png(file, &rgb, width, height)
}
