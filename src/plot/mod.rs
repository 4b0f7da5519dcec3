//! Figures drawn with plotters into PNG files (no GPU).

mod fit;
mod steps;

pub use fit::plot_fit;
pub use steps::plot_steps;

use std::path::Path;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::Error;
use crate::files::write_atomically;
use crate::motion::feet::Side;
use crate::motion::ground::dir_of;
use crate::planning::plan::WorldFootprint;

/// Embedded so figures have text on any machine, without system fonts (DejaVu Sans, see assets/fonts).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

pub(crate) fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The embedded font is known to parse; a failure would only lose text, never the figure.
        let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Colour of steps whose support (stance) foot is `side`.
pub fn stance_colour(side: Side) -> RGBColor {
    match side {
        Side::Left => RGBColor(31, 90, 200),
        Side::Right => RGBColor(215, 70, 40),
    }
}

/// A chart of the ground seen from above, in metres, with the house style: caption, margins, label areas and a light
/// grid; `axes` are the x and y descriptions.
pub(crate) fn ground_chart<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    caption: &str,
    caption_px: u32,
    bounds: (f32, f32, f32, f32),
    axes: (&str, &str),
    file: &Path,
) -> Result<
    ChartContext<
        'a,
        BitMapBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf32, plotters::coord::types::RangedCoordf32>,
    >,
    Error,
> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", caption_px))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(56)
        .build_cartesian_2d(bounds.0..bounds.1, bounds.2..bounds.3)
        .map_err(|e| plot_error(file, e))?;
    chart
        .configure_mesh()
        .x_desc(axes.0)
        .y_desc(axes.1)
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(|e| plot_error(file, e))?;
    Ok(chart)
}

/// A chart of the ground in metres, as [`ground_chart`] makes it.
pub(crate) type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf32, plotters::coord::types::RangedCoordf32>,
>;

/// Footprints as circles of `radius` px (left filled, right open) with a 12 cm tick towards the toes; `what` leads
/// their legend ("planned", or nothing).
pub(crate) fn draw_footprints(
    chart: &mut Chart<'_, '_>,
    prints: &[WorldFootprint],
    colour: RGBColor,
    radius: i32,
    what: &str,
    file: &Path,
) -> Result<(), Error> {
    chart
        .draw_series(prints.iter().map(|f| {
            let tip = f.position + dir_of(f.yaw) * 0.12;
            PathElement::new(vec![(f.position.x, -f.position.y), (tip.x, -tip.y)], colour.stroke_width(2))
        }))
        .map_err(|e| plot_error(file, e))?;
    for side in [Side::Left, Side::Right] {
        let style = if side == Side::Left { colour.filled() } else { colour.stroke_width(2) };
        chart
            .draw_series(
                prints
                    .iter()
                    .filter(|f| f.side == side)
                    .map(move |f| Circle::new((f.position.x, -f.position.y), radius, style)),
            )
            .map_err(|e| plot_error(file, e))?
            .label(format!("{what}{}{} footprints", if what.is_empty() { "" } else { " " }, side.name()))
            .legend(move |(x, y)| Circle::new((x + 9, y), radius, style));
    }
    Ok(())
}

/// The legend in the upper left, on a light box, in the house style.
pub(crate) fn draw_legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, file: &Path) -> Result<(), Error> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(|e| plot_error(file, e))
}

pub(crate) fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::output(path, format!("cannot draw the figure: {e}"))
}

/// Encodes an RGB buffer as PNG and writes it atomically.
pub fn write_png(path: &Path, rgb: &[u8], width: u32, height: u32) -> Result<(), Error> {
    let mut bytes = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut bytes);
    image::ImageEncoder::write_image(encoder, rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| plot_error(path, e))?;
    Ok(write_atomically(path, &bytes)?)
}

/// Plot bounds `(x0, x1, y0, y1)` grown so one metre spans as many pixels on both axes of a `plot_w × plot_h` area.
pub(crate) fn equal_aspect(bounds: (f32, f32, f32, f32), pad: f32, plot_w: f32, plot_h: f32) -> (f32, f32, f32, f32) {
    let (x0, x1, y0, y1) = (bounds.0 - pad, bounds.1 + pad, bounds.2 - pad, bounds.3 + pad);
    let per_px = ((x1 - x0) / plot_w).max((y1 - y0) / plot_h);
    let (grow_x, grow_y) = (0.5 * (per_px * plot_w - (x1 - x0)), 0.5 * (per_px * plot_h - (y1 - y0)));
    (x0 - grow_x, x1 + grow_x, y0 - grow_y, y1 + grow_y)
}
