//! Figures drawn with plotters into PNG files (no GPU).

mod fit;
mod steps;

pub use fit::plot_fit;
pub use steps::plot_steps;

use std::path::Path;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::core::Error;
use crate::core::feet::Side;
use crate::core::library::write_atomically;

/// Embedded so figures have text on any machine, without system fonts (DejaVu Sans, see assets/fonts).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

fn ensure_font() {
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

fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io { path: path.into(), message: format!("cannot draw the figure: {e}"), is_input: false }
}

/// Encodes an RGB buffer as PNG and writes it atomically.
pub fn write_png(path: &Path, rgb: &[u8], width: u32, height: u32) -> Result<(), Error> {
    let mut bytes = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut bytes);
    image::ImageEncoder::write_image(encoder, rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| plot_error(path, e))?;
    write_atomically(path, &bytes)
}

/// Plot bounds `(x0, x1, y0, y1)` grown so one metre spans as many pixels on both axes of a `plot_w × plot_h` area.
fn equal_aspect(bounds: (f32, f32, f32, f32), pad: f32, plot_w: f32, plot_h: f32) -> (f32, f32, f32, f32) {
    let (x0, x1, y0, y1) = (bounds.0 - pad, bounds.1 + pad, bounds.2 - pad, bounds.3 + pad);
    let per_px = ((x1 - x0) / plot_w).max((y1 - y0) / plot_h);
    let (grow_x, grow_y) = (0.5 * (per_px * plot_w - (x1 - x0)), 0.5 * (per_px * plot_h - (y1 - y0)));
    (x0 - grow_x, x1 + grow_x, y0 - grow_y, y1 + grow_y)
}
