//! The report's Figures 3-5: a plan over its path, seen from above.

use std::path::Path as FsPath;

use plotters::prelude::*;

use super::{draw_footprints, draw_legend, ensure_font, equal_aspect, ground_chart, plot_error, write_png};
use crate::Error;
use crate::planning::path::Path;
use crate::planning::plan::Plan;

const PLAN_BLUE: RGBColor = RGBColor(30, 80, 210);
const CONTROL_RED: RGBColor = RGBColor(220, 30, 30);

/// Draws `path` in black with its control points as red dots, the plan's root path in blue and its footprints as
/// blue circles (left filled, right open, a tick towards the toes), axes in metres, `caption` on top.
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
    let mut bounds = (f32::INFINITY, f32::NEG_INFINITY, f32::INFINITY, f32::NEG_INFINITY);
    for &(x, y) in curve
        .iter()
        .chain(&root)
        .chain(footprints.iter().map(|f| (f.position.x, -f.position.y)).collect::<Vec<_>>().iter())
    {
        bounds = (bounds.0.min(x), bounds.1.max(x), bounds.2.min(y), bounds.3.max(y));
    }
    let bounds = equal_aspect(bounds, 0.4, (width - 32 - 56) as f32, (height - 32 - 44 - 30) as f32);
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        area.fill(&WHITE).map_err(|e| plot_error(file, e))?;
        let mut chart = ground_chart(&area, caption, 18, bounds, ("x (m)", "−z (m)"), file)?;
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
