//! The report's Figures 1-2: a library's steps seen from above.

use std::path::Path;

use plotters::prelude::*;

use super::{ensure_font, equal_aspect, ground_chart, plot_error, stance_colour, write_png};
use crate::Error;
use crate::motion::feet::Side;
use crate::motion::library::Library;

/// The report's Figures 1-2: every step's pelvis path seen from above, relative to its support foot (at the origin,
/// facing +X); one line per step, coloured by support side, with the swing foot's landing as a dot.
pub fn plot_steps(library: &Library, title: Option<&str>, path: &Path) -> Result<(), Error> {
    ensure_font();
    let (width, height) = (900u32, 760u32);
    let mut rgb = vec![255u8; (width * height * 3) as usize];
    let mut names: Vec<&str> = Vec::new();
    for s in &library.sources {
        if !names.contains(&s.dataset.as_str()) {
            names.push(&s.dataset);
        }
    }
    let heading = title.map_or_else(|| names.join(", "), str::to_string);
    let caption = format!(
        "{heading}: {} steps ({} left stance, {} right stance)",
        library.steps.len(),
        library.count(Side::Right),
        library.count(Side::Left)
    );
    // Plot forward (+X) to the right and the character's left (−Z) up, as seen from above.
    let mut bounds = (-0.3f32, 0.9f32, -0.6f32, 0.6f32);
    for s in &library.steps {
        for p in s.root.iter().chain([&s.swing_end.position]) {
            bounds = (bounds.0.min(p.x), bounds.1.max(p.x), bounds.2.min(-p.y), bounds.3.max(-p.y));
        }
    }
    // Equal metres per pixel on both axes, so step shapes are not distorted.
    let bounds = equal_aspect(bounds, 0.1, (width - 32 - 56) as f32, (height - 32 - 44 - 30) as f32);
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
        let mut chart = ground_chart(
            &root,
            &caption,
            20,
            bounds,
            ("forward x (m), support foot at 0 facing +x", "left −z (m)"),
            path,
        )?;
        for s in &library.steps {
            let colour = stance_colour(s.support());
            chart
                .draw_series(LineSeries::new(s.root.iter().map(|p| (p.x, -p.y)), colour.mix(0.55).stroke_width(1)))
                .map_err(|e| plot_error(path, e))?;
            let land = s.swing_end.position;
            chart
                .draw_series(std::iter::once(Circle::new((land.x, -land.y), 2, colour.mix(0.8).filled())))
                .map_err(|e| plot_error(path, e))?;
        }
        for side in [Side::Left, Side::Right] {
            let colour = stance_colour(side);
            chart
                .draw_series(std::iter::once(Circle::new((0.0f32, 0.0f32), 0, colour)))
                .map_err(|e| plot_error(path, e))?
                .label(format!("{} stance", side.name()))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(3)));
        }
        chart
            .draw_series(std::iter::once(TriangleMarker::new((0.0f32, 0.0f32), 7, BLACK.filled())))
            .map_err(|e| plot_error(path, e))?
            .label("support foot")
            .legend(|(x, y)| TriangleMarker::new((x + 9, y), 6, BLACK.filled()));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| plot_error(path, e))?;
        root.present().map_err(|e| plot_error(path, e))?;
    }
    write_png(path, &rgb, width, height)
}
