//! Golden-image comparison shared by the GPU test files: a perceptual difference (CIE76 ΔE after a 3×3 blur) with
//! fixed limits, `NAME.new.png` and `NAME.diff.png` written beside a golden that does not match, and
//! `UPDATE_SNAPSHOTS=1` to make a new render the golden (after looking at it).
#![allow(dead_code)]

use std::path::Path;

use footfall::render::Frame;

use super::root;

pub fn save(frame: &Frame, file: &Path) {
    let img = image::RgbaImage::from_raw(frame.width, frame.height, frame.rgba8.clone()).expect("size");
    img.save(file).expect("writes PNG");
}

/// CIELAB (D65) of an sRGB pixel.
pub fn lab(p: &[u8]) -> [f32; 3] {
    let lin = |c: u8| {
        let c = c as f32 / 255.0;
        if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    let (r, g, b) = (lin(p[0]), lin(p[1]), lin(p[2]));
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.9505;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.089;
    let f = |t: f32| if t > 0.008856 { t.cbrt() } else { 7.787 * t + 16.0 / 116.0 };
    [116.0 * f(y) - 16.0, 500.0 * (f(x) - f(y)), 200.0 * (f(y) - f(z))]
}

/// Per-pixel perceptual difference (CIE76 ΔE) after a 3×3 box blur of both images, so a one-pixel shift of an
/// anti-aliased edge costs little while a missing or recoloured shape costs a lot.
pub fn delta_e(a: &[u8], b: &[u8], width: usize, height: usize) -> Vec<f32> {
    let blurred = |img: &[u8]| -> Vec<[f32; 3]> {
        let l: Vec<[f32; 3]> = img.chunks_exact(4).map(lab).collect();
        (0..width * height)
            .map(|i| {
                let (x, y) = ((i % width) as isize, (i / width) as isize);
                let mut sum = [0.0f32; 3];
                let mut n = 0.0;
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let (xx, yy) = (x + dx, y + dy);
                        if xx >= 0 && yy >= 0 && (xx as usize) < width && (yy as usize) < height {
                            let v = l[yy as usize * width + xx as usize];
                            (0..3).for_each(|c| sum[c] += v[c]);
                            n += 1.0;
                        }
                    }
                }
                sum.map(|s| s / n)
            })
            .collect()
    };
    let (la, lb) = (blurred(a), blurred(b));
    la.iter()
        .zip(&lb)
        .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt())
        .collect()
}

/// Mean ΔE allowed: 1 is about the smallest difference a viewer notices side by side; a Mesa update moving edge
/// pixels stays well under it, a shape lost or recoloured goes well over.
pub const MAX_MEAN_DELTA_E: f32 = 1.0;
/// ΔE that 99.5% of pixels must stay under: 10 is a clearly visible change; 0.5% of a 320×180 frame (288 pixels)
/// is less than one footprint, so any lost or moved mark fails.
pub const MAX_P995_DELTA_E: f32 = 10.0;

/// Compares with `tests/snapshots/NAME.png` by the perceptual limits above.
/// Scenes are at most 320×180.
pub fn assert_snapshot(name: &str, frame: &Frame) {
    assert_snapshot_within(name, frame, (320, 180));
}

/// Compares `frame` with its golden; `max` bounds its size (the full interface needs 640×360 for readable text).
pub fn assert_snapshot_within(name: &str, frame: &Frame, max: (u32, u32)) {
    if let Err(e) = check_snapshot(name, frame, max) {
        panic!("{e}");
    }
}

/// The comparison of [`assert_snapshot_within`], returning what differs (for a test that checks several frames
/// and reports them all).
pub fn check_snapshot(name: &str, frame: &Frame, max: (u32, u32)) -> Result<(), String> {
    assert!(frame.width <= max.0 && frame.height <= max.1, "{name}: snapshots are at most {}x{}", max.0, max.1);
    let dir = root().join("tests/snapshots");
    let golden = dir.join(format!("{name}.png"));
    // For refactors: every frame's exact pixels, to compare byte for byte with another build's (scripts/outputs.sh).
    if let Some(dump) = std::env::var_os("FOOTFALL_FRAME_DUMP") {
        std::fs::create_dir_all(&dump).expect("creates the dump folder");
        std::fs::write(Path::new(&dump).join(format!("{name}.rgba")), &frame.rgba8).expect("writes the frame");
    }
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1") {
        save(frame, &golden);
        return Ok(());
    }
    let expected = image::open(&golden)
        .unwrap_or_else(|e| panic!("{}: {e}; look at a new render, then UPDATE_SNAPSHOTS=1", golden.display()))
        .to_rgba8();
    assert_eq!((expected.width(), expected.height()), (frame.width, frame.height), "{name}: size");
    let (w, h) = (frame.width as usize, frame.height as usize);
    let de = delta_e(&frame.rgba8, expected.as_raw(), w, h);
    let mean = de.iter().sum::<f32>() / de.len() as f32;
    let mut sorted = de.clone();
    sorted.sort_by(f32::total_cmp);
    let p995 = sorted[(sorted.len() as f32 * 0.995) as usize].min(sorted[sorted.len() - 1]);
    if mean > MAX_MEAN_DELTA_E || p995 > MAX_P995_DELTA_E {
        let new = dir.join(format!("{name}.new.png"));
        let diff_file = dir.join(format!("{name}.diff.png"));
        save(frame, &new);
        let diff: Vec<u8> = de
            .iter()
            .flat_map(|&d| {
                let v = (d * 12.0).min(255.0) as u8;
                [v, v, v, 255]
            })
            .collect();
        save(&Frame { width: frame.width, height: frame.height, rgba8: diff }, &diff_file);
        return Err(format!(
            "{name}: mean ΔE {mean:.2} (limit {MAX_MEAN_DELTA_E}), 99.5th percentile {p995:.1} (limit \
             {MAX_P995_DELTA_E}); see {} and {}",
            new.display(),
            diff_file.display()
        ));
    }
    Ok(())
}
