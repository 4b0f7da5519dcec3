//! A resynthesized capture seen from above: the path made from it, the capture's pelvis and footprints, and the
//! planned ones.

use std::path::Path as FsPath;

use plotters::prelude::*;

use super::CaptureResult;
use crate::Error;
use crate::plot::{draw_footprints, draw_legend, ensure_font, equal_aspect, ground_chart, plot_error, write_png};

const PLAN_BLUE: RGBColor = RGBColor(30, 80, 210);
const CAPTURE_GREEN: RGBColor = RGBColor(20, 150, 60);
const CONTROL_RED: RGBColor = RGBColor(220, 30, 30);

/// Height of the legend's band above the data, px.
const LEGEND_PX: f32 = 190.0;

/// Draws `case` into `file` with `caption` on top: the path in black with its control points in red, the capture's
/// pelvis track and footprints in green, the plan's in blue (left feet filled, right open, a tick towards the toes).
pub fn plot_case(case: &CaptureResult, caption: &str, file: &FsPath) -> Result<(), Error> {
    ensure_font();
    let (width, height) = (900u32, 760u32);
    let mut rgb = vec![255u8; (width * height * 3) as usize];
    let d = &case.detail;
    let flip = |p: glam::Vec2| (p.x, -p.y);
    let curve: Vec<(f32, f32)> = {
        let n = (d.path.duration_s() / 0.02).ceil() as usize;
        (0..=n).map(|i| flip(d.path.at(d.path.start_s() + i as f32 * 0.02).position)).collect()
    };
    let planned_root: Vec<(f32, f32)> = d.plan.root_track().map(|r| flip(r.position)).collect();
    let captured_root: Vec<(f32, f32)> = d.truth.root.iter().map(|&p| flip(p)).collect();
    let (planned, captured) = (d.plan.footprints(), d.truth.footprints.clone());
    let mut bounds = (f32::INFINITY, f32::NEG_INFINITY, f32::INFINITY, f32::NEG_INFINITY);
    let prints = planned.iter().chain(&captured).map(|f| flip(f.position));
    for (x, y) in curve.iter().chain(&planned_root).chain(&captured_root).copied().chain(prints) {
        bounds = (bounds.0.min(x), bounds.1.max(x), bounds.2.min(y), bounds.3.max(y));
    }
    // A band above the data holds the legend, so it never hides a footprint.
    let (plot_w, plot_h) = ((width - 32 - 56) as f32, (height - 32 - 44 - 30) as f32);
    let b = equal_aspect(bounds, 0.3, plot_w, plot_h - LEGEND_PX);
    let bounds = (b.0, b.1, b.2, b.3 + LEGEND_PX * (b.1 - b.0) / plot_w);
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        area.fill(&WHITE).map_err(|e| plot_error(file, e))?;
        let mut chart = ground_chart(&area, caption, 15, bounds, ("x (m)", "−z (m)"), file)?;
        chart
            .draw_series(LineSeries::new(curve, BLACK.stroke_width(1)))
            .map_err(|e| plot_error(file, e))?
            .label("path (the capture's pelvis at the control points)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(1)));
        chart
            .draw_series(d.path.points().iter().map(|p| Circle::new(flip(p.position), 3, CONTROL_RED.filled())))
            .map_err(|e| plot_error(file, e))?
            .label("control points")
            .legend(|(x, y)| Circle::new((x + 9, y), 3, CONTROL_RED.filled()));
        chart
            .draw_series(LineSeries::new(captured_root, CAPTURE_GREEN.mix(0.8).stroke_width(2)))
            .map_err(|e| plot_error(file, e))?
            .label("captured pelvis")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], CAPTURE_GREEN.stroke_width(2)));
        chart
            .draw_series(LineSeries::new(planned_root, PLAN_BLUE.mix(0.8).stroke_width(2)))
            .map_err(|e| plot_error(file, e))?
            .label("planned root")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], PLAN_BLUE.stroke_width(2)));
        if let Some(start) = d.truth.root.first() {
            chart
                .draw_series(std::iter::once(TriangleMarker::new(flip(*start), 9, BLACK.filled())))
                .map_err(|e| plot_error(file, e))?
                .label("start")
                .legend(|(x, y)| TriangleMarker::new((x + 9, y), 6, BLACK.filled()));
        }
        draw_footprints(&mut chart, &captured, CAPTURE_GREEN, 7, "captured", file)?;
        draw_footprints(&mut chart, &planned, PLAN_BLUE, 4, "planned", file)?;
        draw_legend(&mut chart, file)?;
        area.present().map_err(|e| plot_error(file, e))?;
    }
    write_png(file, &rgb, width, height)
}
