//! Animated GIFs of rendered frames, small and on time: one palette for the whole animation (so a colour that does
//! not change keeps its index from frame to frame), each frame after the first only the rectangle that changed, with
//! the unchanged pixels inside it transparent, LZW-coded in parallel; delays in whole hundredths of a second that
//! add up to the frames' own length (7, 7, 6, … at 15 fps) instead of each rounded alike.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::Frame;

/// Colours of the palette the frames are drawn in; the 256th index is the transparent one.
const COLOURS: usize = 255;
/// The transparent index: a pixel the frame leaves as the previous one drew it.
const TRANSPARENT: u8 = 255;
/// Frames the palette is learnt from, spread over the animation: enough to see every colour a walk shows (the
/// character from each side, the ground round the path), few enough to learn in a fraction of a second.
const PALETTE_FRAMES: usize = 8;
/// NeuQuant's sampling factor (1 looks at every pixel, 30 at one in thirty): 10 is its own recommended trade.
const PALETTE_SAMPLING: i32 = 10;
/// Most a channel of a pixel may differ from what the canvas shows there and be left as it is, of 255, for a
/// camera that travels ([`encode_gif`]'s `travelling`): about the palette's own error, and it never adds up (each
/// frame is compared with what is shown). A still camera keeps every change: there the floor does not slide, and a
/// tolerance would only leave faint rings where the shadow passed.
pub const TRAVELLING_TOLERANCE: u8 = 10;
/// Shortest delay written, hundredths of a second: browsers play 0 and 1 as 10.
pub const MIN_DELAY_CS: u16 = 2;

/// Why frames could not be made into a GIF.
#[derive(Debug, thiserror::Error)]
pub enum GifError {
    /// There were no frames.
    #[error("a GIF needs at least one frame")]
    NoFrames,
    /// A frame's size differs from the first's, or is beyond what a GIF holds.
    #[error("frame {index} is {width}x{height}: a GIF's frames share one size of at most 65535x65535")]
    Size {
        /// The frame at fault.
        index: usize,
        /// Its width, px.
        width: u32,
        /// Its height, px.
        height: u32,
    },
    /// A frame's pixel buffer is not `width * height * 4` bytes.
    #[error("frame {0}'s buffer does not hold its width times its height RGBA pixels")]
    Buffer(usize),
    /// The encoder refused.
    #[error("encoding the GIF: {0}")]
    Encoding(#[from] gif::EncodingError),
}

/// The delays of `frames` frames at `fps`, hundredths of a second: frame k lasts from `ceil(100 k / fps)` to
/// `ceil(100 (k + 1) / fps)`, so the delays add up to the frames' length within a hundredth (unless a delay is
/// raised to [`MIN_DELAY_CS`]).
pub fn delays_cs(frames: usize, fps: f32) -> Vec<u16> {
    let fps = if fps.is_finite() && fps > 0.0 { fps as f64 } else { 1.0 };
    // Less a hair, so a whole number of hundredths is not pushed to the next by rounding (100 * 3 / 15).
    let at = |k: usize| (100.0 * k as f64 / fps - 1e-6).ceil().max(0.0);
    (0..frames).map(|k| ((at(k + 1) - at(k)).clamp(0.0, u16::MAX as f64) as u16).max(MIN_DELAY_CS)).collect()
}

/// A palette of [`COLOURS`] learnt from a few of `frames`, as `r, g, b` bytes, and a table from every colour the
/// frames show (all 24 bits, so two shades of the floor a palette colour apart never fall in one bin) to the nearest
/// of them.
struct Palette {
    rgb: Vec<u8>,
    table: Vec<u8>,
}

/// Pixel `p`'s colour as a 24-bit key.
fn key(p: &[u8]) -> usize {
    (usize::from(p[0]) << 16) | (usize::from(p[1]) << 8) | usize::from(p[2])
}

impl Palette {
    fn learn(frames: &[Frame]) -> Self {
        let step = frames.len().div_ceil(PALETTE_FRAMES).max(1);
        let sample: Vec<u8> = frames.iter().step_by(step).flat_map(|f| f.rgba8.iter().copied()).collect();
        let quant = color_quant::NeuQuant::new(PALETTE_SAMPLING, COLOURS, &sample);
        let rgb = quant.color_map_rgb();
        let colours: Vec<[i32; 3]> = rgb.chunks_exact(3).map(|c| [c[0], c[1], c[2]].map(i32::from)).collect();
        // The colours the frames show, then the nearest palette colour of each: a walk shows a few hundred
        // thousand of the 16.7 million.
        let seen: Vec<AtomicU64> = (0..(1 << 24) / 64).map(|_| AtomicU64::new(0)).collect();
        frames.par_iter().for_each(|f| {
            for p in f.rgba8.chunks_exact(4) {
                let key = key(p);
                let (word, bit) = (&seen[key / 64], 1 << (key % 64));
                // Most pixels show a colour seen already: a load is far cheaper than an atomic write.
                if word.load(Ordering::Relaxed) & bit == 0 {
                    word.fetch_or(bit, Ordering::Relaxed);
                }
            }
        });
        let keys: Vec<usize> = seen
            .iter()
            .enumerate()
            .flat_map(|(w, bits)| {
                let bits = bits.load(Ordering::Relaxed);
                (0..64).filter(move |b| bits & (1 << b) != 0).map(move |b| w * 64 + b)
            })
            .collect();
        let nearest: Vec<u8> = keys
            .par_iter()
            .map(|&key| {
                let c = [(key >> 16) as i32, ((key >> 8) & 255) as i32, (key & 255) as i32];
                let distance = |p: &[i32; 3]| (0..3).map(|i| (p[i] - c[i]).pow(2)).sum::<i32>();
                colours.iter().enumerate().min_by_key(|(_, p)| distance(p)).map_or(0, |(i, _)| i as u8)
            })
            .collect();
        let mut table = vec![0u8; 1 << 24];
        for (key, index) in keys.into_iter().zip(nearest) {
            table[key] = index;
        }
        Self { rgb, table }
    }

    fn index(&self, rgba: &[u8]) -> Vec<u8> {
        rgba.chunks_exact(4).map(|p| self.table[key(p)]).collect()
    }

    /// The palette as a GIF's global colour table: 256 entries, the transparent one black.
    fn table_bytes(&self) -> Vec<u8> {
        let mut bytes = self.rgb.clone();
        bytes.resize(256 * 3, 0);
        bytes
    }
}

/// Frame `current` (its palette indices and its own colours `rgba`, `width` wide) as what it changes on `canvas`
/// (what the frames before it show, updated to what this one shows): the rectangle round the pixels that differ,
/// unchanged pixels inside it transparent; a single transparent pixel where nothing changed. A pixel whose colour is
/// within `tolerance` of what the canvas shows there is left as it is: the faint edges of a grid sliding under a
/// travelling camera would otherwise rewrite most of every frame.
fn changes(
    canvas: &mut [u8],
    current: &[u8],
    rgba: &[u8],
    palette: &[u8],
    width: usize,
    tolerance: u8,
) -> gif::Frame<'static> {
    let near = |shown: u8, p: &[u8]| {
        let c = &palette[3 * shown as usize..3 * shown as usize + 3];
        (0..3).all(|i| c[i].abs_diff(p[i]) <= tolerance)
    };
    // Which pixels are written, row by row, and the rectangle round them.
    let mut written = vec![false; current.len()];
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for (i, ((shown, &new), p)) in canvas.iter_mut().zip(current).zip(rgba.chunks_exact(4)).enumerate() {
        if *shown != new && !near(*shown, p) {
            *shown = new;
            written[i] = true;
            let (x, y) = (i % width, i / width);
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y);
        }
    }
    if x0 == usize::MAX {
        return gif::Frame::from_indexed_pixels(1, 1, vec![TRANSPARENT], Some(TRANSPARENT));
    }
    let mut pixels = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        let row = y * width;
        pixels.extend((row + x0..=row + x1).map(|i| if written[i] { current[i] } else { TRANSPARENT }));
    }
    // Sizes were checked to fit u16 before.
    let mut frame =
        gif::Frame::from_indexed_pixels((x1 - x0 + 1) as u16, (y1 - y0 + 1) as u16, pixels, Some(TRANSPARENT));
    (frame.left, frame.top) = (x0 as u16, y0 as u16);
    frame
}

/// `frames` (all one size) as a looping GIF at `fps`; `travelling` where the camera moves from frame to frame (see
/// [`TRAVELLING_TOLERANCE`]).
pub fn encode_gif(frames: &[Frame], fps: f32, travelling: bool) -> Result<Vec<u8>, GifError> {
    let tolerance = if travelling { TRAVELLING_TOLERANCE } else { 0 };
    let first = frames.first().ok_or(GifError::NoFrames)?;
    let (width, height) = (first.width, first.height);
    for (index, f) in frames.iter().enumerate() {
        if (f.width, f.height) != (width, height) || width > u16::MAX as u32 || height > u16::MAX as u32 {
            return Err(GifError::Size { index, width: f.width, height: f.height });
        }
        if f.rgba8.len() != width as usize * height as usize * 4 {
            return Err(GifError::Buffer(index));
        }
    }
    let palette = Palette::learn(frames);
    let indexed: Vec<Vec<u8>> = frames.par_iter().map(|f| palette.index(&f.rgba8)).collect();
    let delays = delays_cs(frames.len(), fps);
    // What each frame writes depends on what the ones before left on the canvas, so this runs in order; it is a
    // pass over the pixels, and the LZW coding after it, most of the time, runs in parallel.
    let mut canvas = indexed[0].clone();
    let mut coded = vec![gif::Frame::from_indexed_pixels(width as u16, height as u16, indexed[0].clone(), None)];
    for (current, frame) in indexed.iter().zip(frames).skip(1) {
        coded.push(changes(&mut canvas, current, &frame.rgba8, &palette.rgb, width as usize, tolerance));
    }
    coded.par_iter_mut().zip(&delays).for_each(|(frame, &delay)| {
        frame.delay = delay;
        frame.dispose = gif::DisposalMethod::Keep;
        frame.make_lzw_pre_encoded();
    });
    let mut bytes = Vec::new();
    {
        let mut encoder = gif::Encoder::new(&mut bytes, width as u16, height as u16, &palette.table_bytes())?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        for frame in &coded {
            encoder.write_lzw_pre_encoded_frame(frame)?;
        }
    }
    Ok(bytes)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// A frame of `width` × `height` painted pixel by pixel (also the animated PNG's tests' frames).
    pub(in crate::render) fn frame(width: u32, height: u32, paint: impl Fn(u32, u32) -> [u8; 4]) -> Frame {
        let rgba8 = (0..height).flat_map(|y| (0..width).map(move |x| (x, y))).flat_map(|(x, y)| paint(x, y)).collect();
        Frame { width, height, rgba8 }
    }

    #[test]
    fn delays_add_up_to_the_frames_length() {
        let d = delays_cs(151, 15.0);
        assert_eq!(&d[..6], &[7, 7, 6, 7, 7, 6]);
        let total: u32 = d.iter().map(|&c| c as u32).sum();
        assert_eq!(total, 1007, "151 frames at 15 fps last 10.07 s");
        assert!(delays_cs(10, 30.0).iter().all(|&c| c == 3 || c == 4));
        assert_eq!(delays_cs(3, 1000.0), vec![MIN_DELAY_CS; 3]);
    }

    #[test]
    fn a_gif_decodes_to_its_frames_and_writes_only_what_changed() {
        // A moving square on a gradient: the gradient is written once.
        let frames: Vec<Frame> = (0..6)
            .map(|k| {
                frame(64, 40, |x, y| {
                    if (10 + 4 * k..18 + 4 * k).contains(&x) && (10..18).contains(&y) {
                        [200, 30, 30, 255]
                    } else {
                        // Bands of 40 colours: few enough for the palette to hold each exactly.
                        [(x / 8 * 30) as u8, (y / 8 * 50) as u8, 120, 255]
                    }
                })
            })
            .collect();
        let bytes = encode_gif(&frames, 15.0, false).expect("encodes");
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(bytes.as_slice()).expect("a GIF");
        let mut rects = Vec::new();
        while let Some(f) = decoder.read_next_frame().expect("a frame") {
            rects.push((f.left, f.top, f.width, f.height, f.delay));
        }
        assert_eq!(rects.len(), 6);
        assert_eq!(rects[0], (0, 0, 64, 40, 7));
        for r in &rects[1..] {
            assert!(r.2 <= 12 && r.3 == 8, "frame rectangle {r:?}: only the square's old and new place");
        }
        // Composited, every frame is its source within the palette's error.
        let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(&bytes)).expect("decodes");
        let decoded = image::AnimationDecoder::into_frames(decoder).collect_frames().expect("frames");
        for (k, (d, f)) in decoded.iter().zip(&frames).enumerate() {
            let worst = d.buffer().as_raw().iter().zip(&f.rgba8).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
            assert!(worst <= 6, "frame {k}: a channel off by {worst}");
        }
    }

    #[test]
    fn mismatched_frames_are_errors() {
        let a = frame(4, 4, |_, _| [0, 0, 0, 255]);
        let b = frame(5, 4, |_, _| [0, 0, 0, 255]);
        assert!(matches!(encode_gif(&[a, b], 15.0, false), Err(GifError::Size { index: 1, .. })));
        assert!(matches!(encode_gif(&[], 15.0, false), Err(GifError::NoFrames)));
    }
}
