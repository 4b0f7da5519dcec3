//! Animated PNGs of rendered frames: every colour kept (a GIF's palette of 255 bands the floor's gradient and the
//! character's shading), each frame after the first only the rectangle that changed, its unchanged pixels
//! transparent and blended over what is shown, with the GIF's delays (7, 7, 6, … hundredths at 15 fps). Browsers,
//! GitHub and most viewers play APNG; a viewer that does not shows the first frame.

use rayon::prelude::*;

use super::Frame;
use super::animation::delays_cs;

/// Why frames could not be made into an animated PNG.
#[derive(Debug, thiserror::Error)]
pub enum ApngError {
    /// There were no frames.
    #[error("an animated PNG needs at least one frame")]
    NoFrames,
    /// A frame's size or buffer differs from the first's.
    #[error("frame {index} is {width}x{height} with {bytes} bytes: an animated PNG's frames share the first's size")]
    Size {
        /// The frame at fault.
        index: usize,
        /// Its width, px.
        width: u32,
        /// Its height, px.
        height: u32,
        /// Its buffer's length.
        bytes: usize,
    },
    /// The encoder refused.
    #[error("encoding the animated PNG: {0}")]
    Encoding(#[from] png::EncodingError),
}

/// What one frame writes: where, how big, and its RGBA pixels (transparent where the frame before shows the same).
struct Patch {
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    rgba: Vec<u8>,
}

/// The rectangle of `current` that differs from `previous` (both RGBA, `width` wide), with the pixels inside it that
/// do not differ transparent; a single transparent pixel where nothing changed.
fn patch(previous: &[u8], current: &[u8], width: usize) -> Patch {
    let height = current.len() / 4 / width.max(1);
    let differs = |x: usize, y: usize| {
        let i = 4 * (y * width + x);
        previous[i..i + 3] != current[i..i + 3]
    };
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for y in 0..height {
        for x in 0..width {
            if differs(x, y) {
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x + 1), y1.max(y + 1));
            }
        }
    }
    if x0 == usize::MAX {
        return Patch { x: 0, y: 0, width: 1, height: 1, rgba: vec![0; 4] };
    }
    let mut rgba = Vec::with_capacity(4 * (x1 - x0) * (y1 - y0));
    for y in y0..y1 {
        for x in x0..x1 {
            let i = 4 * (y * width + x);
            if differs(x, y) {
                rgba.extend_from_slice(&current[i..i + 3]);
                rgba.push(255);
            } else {
                rgba.extend_from_slice(&[0, 0, 0, 0]);
            }
        }
    }
    Patch { x: x0 as u32, y: y0 as u32, width: (x1 - x0) as u32, height: (y1 - y0) as u32, rgba }
}

/// `frames` (all one size) as an animated PNG playing at `fps`, looping forever.
pub fn encode_apng(frames: &[Frame], fps: f32) -> Result<Vec<u8>, ApngError> {
    let first = frames.first().ok_or(ApngError::NoFrames)?;
    let (width, height) = (first.width, first.height);
    let bytes = width as usize * height as usize * 4;
    if let Some((index, f)) =
        frames.iter().enumerate().find(|(_, f)| f.width != width || f.height != height || f.rgba8.len() != bytes)
    {
        return Err(ApngError::Size { index, width: f.width, height: f.height, bytes: f.rgba8.len() });
    }
    // The first frame whole and opaque; each later one only where it differs from the one before.
    let opaque: Vec<u8> = first.rgba8.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
    let mut patches = vec![Patch { x: 0, y: 0, width, height, rgba: opaque }];
    patches.par_extend(frames.par_windows(2).map(|w| patch(&w[0].rgba8, &w[1].rgba8, width as usize)));
    let delays = delays_cs(frames.len(), fps);
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_animated(frames.len() as u32, 0)?;
        let mut writer = encoder.write_header()?;
        for (k, (p, &delay)) in patches.iter().zip(&delays).enumerate() {
            // Back to the corner first: a position and a size are each checked against the other already set.
            writer.set_frame_position(0, 0)?;
            writer.set_frame_dimension(p.width, p.height)?;
            writer.set_frame_position(p.x, p.y)?;
            writer.set_frame_delay(delay, 100)?;
            writer.set_dispose_op(png::DisposeOp::None)?;
            // The first frame replaces the (transparent) canvas; later ones leave it where they are transparent.
            writer.set_blend_op(if k == 0 { png::BlendOp::Source } else { png::BlendOp::Over })?;
            writer.write_image_data(&p.rgba)?;
        }
        writer.finish()?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::animation::tests::frame;

    /// Every frame of `bytes` as the decoder composes it: RGBA, width × height.
    fn played(bytes: &[u8]) -> Vec<Vec<u8>> {
        let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        decoder.set_transformations(png::Transformations::EXPAND);
        let mut reader = decoder.read_info().expect("a PNG");
        let (w, h) = (reader.info().width as usize, reader.info().height as usize);
        let frames = reader.info().animation_control().map_or(1, |a| a.num_frames);
        let mut canvas = vec![0u8; w * h * 4];
        let mut out = Vec::new();
        for _ in 0..frames {
            let mut buf = vec![0; reader.output_buffer_size().expect("sized")];
            reader.next_frame(&mut buf).expect("a frame");
            let fc = reader.info().frame_control().copied().expect("fcTL");
            let (fw, fx, fy) = (fc.width as usize, fc.x_offset as usize, fc.y_offset as usize);
            for y in 0..fc.height as usize {
                for x in 0..fw {
                    let (s, d) = (4 * (y * fw + x), 4 * ((y + fy) * w + x + fx));
                    let over = fc.blend_op == png::BlendOp::Over;
                    if !over || buf[s + 3] == 255 {
                        canvas[d..d + 4].copy_from_slice(&buf[s..s + 4]);
                    }
                }
            }
            out.push(canvas.clone());
        }
        out
    }

    #[test]
    fn it_plays_back_every_frame_exactly_and_writes_only_what_changed() {
        // A still floor with a square that moves one pixel a frame, then a frame that changes nothing.
        let at = |k: u32| {
            move |x: u32, y: u32| {
                if (k..k + 3).contains(&x) && (2..5).contains(&y) { [200, 30, 30, 255] } else { [120, 110, 100, 255] }
            }
        };
        let frames: Vec<Frame> = (0..4).map(|k| frame(32, 16, at(k))).chain([frame(32, 16, at(3))]).collect();
        let bytes = encode_apng(&frames, 15.0).expect("encodes");
        let shown = played(&bytes);
        assert_eq!(shown.len(), frames.len());
        for (k, (s, f)) in shown.iter().zip(&frames).enumerate() {
            assert_eq!(s, &f.rgba8, "frame {k}");
        }
        // The second frame writes the 4 × 3 pixels the square left and entered, not the whole picture.
        let mut decoder = png::Decoder::new(std::io::Cursor::new(&bytes[..]));
        decoder.set_transformations(png::Transformations::EXPAND);
        let mut reader = decoder.read_info().expect("a PNG");
        let mut buf = vec![0; reader.output_buffer_size().expect("sized")];
        reader.next_frame(&mut buf).expect("first");
        reader.next_frame(&mut buf).expect("second");
        let fc = reader.info().frame_control().copied().expect("fcTL");
        assert_eq!((fc.x_offset, fc.y_offset, fc.width, fc.height), (0, 2, 4, 3));
        // Delays as the GIF's: 7, 7, 6, … hundredths at 15 fps.
        assert_eq!((fc.delay_num, fc.delay_den), (7, 100));
    }

    #[test]
    fn frames_of_another_size_are_refused() {
        let frames = [frame(4, 4, |_, _| [0; 4]), frame(4, 3, |_, _| [0; 4])];
        assert!(matches!(encode_apng(&frames, 15.0), Err(ApngError::Size { index: 1, .. })));
        assert!(matches!(encode_apng(&[], 15.0), Err(ApngError::NoFrames)));
    }
}
