//! `footfall render` end to end on the headless GPU: a frame, a sequence and a GIF of the requested sizes, and clear
//! errors (exit code 2) for bad sizes, characters and missing outputs.
#![cfg(feature = "render")]

use std::path::Path;
use std::process::{Command, Output};

fn footfall(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(args)
        .current_dir(crate::common::root())
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("runs")
}

fn ok(out: &Output) {
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

fn arg(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

#[test]
fn writes_a_frame_a_sequence_and_a_gif() {
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("frame.png");
    let seq = dir.path().join("seq");
    let gif = dir.path().join("walk.gif");
    let out = footfall(&[
        "render",
        "--library",
        "assets/mocap/bandai",
        "--path",
        "line",
        "--time",
        "1.5",
        "--size",
        "160x100",
        "--out",
        arg(&png),
        "--out-dir",
        arg(&seq),
        "--frames",
        "2",
        "--timings",
    ]);
    ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("rendering on ") && stdout.contains("median"), "{stdout}");
    let frame = image::open(&png).expect("PNG written");
    assert_eq!((frame.width(), frame.height()), (160, 100));
    for k in 0..2 {
        let f = image::open(seq.join(format!("frame_{k:04}.png"))).expect("sequence frame");
        assert_eq!((f.width(), f.height()), (160, 100));
    }
    let out = footfall(&[
        "render",
        "--library",
        "assets/mocap/bandai",
        "--size",
        "96x64",
        "--frames",
        "3",
        "--gif",
        arg(&gif),
    ]);
    ok(&out);
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(std::fs::File::open(&gif).expect("gif")))
        .expect("a GIF");
    let frames = image::AnimationDecoder::into_frames(decoder).collect_frames().expect("frames");
    assert_eq!(frames.len(), 3);
    assert_eq!(frames[0].buffer().dimensions(), (96, 64));
}

#[test]
fn an_animated_png_plays_the_sequence_s_frames_exactly_in_pillow() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (seq, apng) = (dir.path().join("seq"), dir.path().join("walk.apng"));
    let out = footfall(&[
        "render",
        "--library",
        "assets/mocap/bandai",
        "--size",
        "96x64",
        "--frames",
        "4",
        "--out-dir",
        arg(&seq),
        "--apng",
        arg(&apng),
    ]);
    ok(&out);
    // Each frame as Pillow composes it (APNG's sub-rectangles blended over the frame before) against the same
    // frame written alone; and each frame's duration.
    let script = r#"
import sys
from PIL import Image, ImageChops
im = Image.open(sys.argv[1])
print(im.n_frames)
for k in range(im.n_frames):
    im.seek(k)
    alone = Image.open(f"{sys.argv[2]}/frame_{k:04}.png").convert("RGB")
    diff = ImageChops.difference(im.convert("RGB"), alone)
    print(max(hi for lo, hi in diff.getextrema()), im.info["duration"])
"#;
    let read = Command::new(crate::common::python())
        .args(["-c", script, arg(&apng), arg(&seq)])
        .output()
        .expect("python runs");
    assert!(read.status.success(), "{}", String::from_utf8_lossy(&read.stderr));
    let said = String::from_utf8_lossy(&read.stdout);
    let lines: Vec<&str> = said.lines().collect();
    assert_eq!(lines.first(), Some(&"4"), "{said}");
    // Exact colours, and 15 fps as hundredths that add up: 7, 7, 6, 7.
    let frames: Vec<(u32, f32)> = lines[1..]
        .iter()
        .map(|l| {
            let mut w = l.split_whitespace();
            (w.next().and_then(|d| d.parse().ok()).unwrap_or(999), w.next().and_then(|d| d.parse().ok()).unwrap_or(0.0))
        })
        .collect();
    assert_eq!(frames, [(0, 70.0), (0, 70.0), (0, 60.0), (0, 70.0)], "{said}");
}

#[test]
fn bad_requests_exit_2_with_one_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("frame.png");
    let jpg = dir.path().join("frame.jpg");
    let empty = dir.path().join("empty.json");
    std::fs::write(&empty, "").expect("written");
    for (args, expected) in [
        (vec!["render", "--out", arg(dir.path())], "is a folder: give a file name in it"),
        (vec!["render", "--out", arg(&jpg)], "--out writes PNG: give a file ending in .png"),
        (vec!["render", "--gif", arg(&png)], "--gif writes GIF: give a file ending in .gif"),
        (vec!["render", "--apng", arg(&jpg)], "--apng writes APNG: give a file ending in .png"),
        (vec!["render", "--path", "spirl", "--out", arg(&png)], "did you mean spiral?"),
        (vec!["render", "--path", arg(&empty), "--out", arg(&png)], "the file is empty"),
        (vec!["render", "--size", "0x10", "--out", arg(&png)], "width and height must be whole numbers"),
        (vec!["render", "--camera", "1,2", "--out", arg(&png)], "YAW_DEG,PITCH_DEG,DISTANCE_M"),
        (vec!["render", "--camera", "0,90,0", "--out", arg(&png)], "the distance, 0, must be more than 0 m"),
        (vec!["render", "--character", "tests/gltf_bad/no_skin.gltf", "--out", arg(&png)], "has no skin"),
        (vec!["render", "--character", "nowhere.glb", "--out", arg(&png)], "nowhere.glb"),
        (vec!["render", "--library", "assets/mocap/cmu-03"], "nothing to write"),
        (vec!["render", "--time", "nan", "--out", arg(&png)], "nan is not a time in seconds"),
        (vec!["render", "--time", "inf", "--out", arg(&png)], "inf is not a time in seconds"),
        (vec!["render", "--frames", "0", "--out-dir", arg(dir.path())], "0 is not in 1.."),
        (vec!["render", "--out", arg(&png), "--gif", arg(&png)], "--out and --gif both name"),
    ] {
        let out = footfall(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: expected '{expected}' in {err}");
        assert!(!png.exists() && !jpg.exists(), "{args:?} left a file behind");
    }
}

#[test]
fn a_short_walk_is_framed_whole_head_and_feet() {
    // Two metres: the character is the tallest thing in the picture and the last footprint the furthest. Framed on
    // joints and ankles, the head (0.2 m above its joint) and that foot were cut off at the picture's edges.
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("short.json");
    std::fs::write(
        &path,
        r#"{"name": "short", "control_points": [{"x": 0, "z": 0}, {"x": 1, "z": 0}, {"x": 2, "z": 0}]}"#,
    )
    .expect("written");
    let png = dir.path().join("short.png");
    ok(&footfall(&["render", "--path", arg(&path), "--size", "320x180", "--out", arg(&png)]));
    let frame = image::open(&png).expect("PNG written").to_rgb8();
    // The ground is a grey beige with darker grid lines; the character, footprints, path and its dots are not.
    let marked = |x: u32, y: u32| {
        let [r, g, b] = frame.get_pixel(x, y).0;
        let (hi, lo) = (r.max(g).max(b), r.min(g).min(b));
        hi > 232 || hi - lo > 45
    };
    let (w, h) = (frame.width(), frame.height());
    let edge: Vec<(u32, u32)> =
        (0..w).flat_map(|x| [(x, 0), (x, h - 1)]).chain((0..h).flat_map(|y| [(0, y), (w - 1, y)])).collect();
    let touching = edge.iter().filter(|&&(x, y)| marked(x, y)).count();
    let inside = (0..w).flat_map(|x| (0..h).map(move |y| (x, y))).filter(|&(x, y)| marked(x, y)).count();
    assert!(inside > 500, "the walk is drawn: {inside} marked pixels");
    assert_eq!(touching, 0, "{touching} marked pixels on the picture's edge");
}

/// Pixels of saturated colour: the character's stripes and the footprints, not the grey ground or pale sky.
fn coloured_pixels(frame: &image::RgbImage) -> usize {
    frame
        .pixels()
        .filter(|p| {
            let [r, g, b] = p.0;
            r.max(g).max(b) - r.min(g).min(b) > 60
        })
        .count()
}

#[test]
fn a_camera_given_by_its_angles_looks_down_on_the_ground_and_sees_the_character() {
    // It orbited the framing's target, which the framing had re-centred metres below the ground for a long walk:
    // `--camera=90,10,4` on `jog` showed the ground as a ceiling over an empty sky.
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("side.png");
    ok(&footfall(&[
        "render",
        "--path",
        "jog",
        "--time",
        "0",
        "--camera=90,10,4",
        "--size",
        "320x180",
        "--out",
        arg(&png),
    ]));
    let frame = image::open(&png).expect("PNG written").to_rgb8();
    let (w, h) = (frame.width(), frame.height());
    // The sky is a pale blue-grey (blue above red), the ground a beige (red above blue).
    let bluish = |y: u32| {
        (0..w)
            .filter(|&x| {
                let [r, _, b] = frame.get_pixel(x, y).0;
                b > r
            })
            .count() as u32
    };
    assert!(bluish(0) > w * 9 / 10, "the top row is sky: {} of {w} bluish", bluish(0));
    assert!(bluish(h - 1) < w / 10, "the bottom row is ground: {} of {w} bluish", bluish(h - 1));
    // The character stands at the path's start, near the picture's middle: saturated colours there.
    let coloured = coloured_pixels(&frame);
    assert!(coloured > 40, "the character is seen: {coloured} coloured pixels");
}

#[test]
fn a_follow_shot_given_its_angles_keeps_following() {
    // With --camera the follow shot was fixed where it started, and a runner left the picture.
    let dir = tempfile::tempdir().expect("temp dir");
    let seq = dir.path().join("seq");
    let args = ["render", "--path", "jog", "--time", "2", "--follow", "--camera=-90,8,4", "--size", "320x180"];
    ok(&footfall(&[&args[..], &["--frames", "4", "--fps", "1", "--out-dir", arg(&seq)]].concat()));
    // Measured: 189-208 coloured pixels in each of the 4 frames; fixed, 191, 87, 35 and 35.
    for k in 0..4 {
        let frame = image::open(seq.join(format!("frame_{k:04}.png"))).expect("frame").to_rgb8();
        let coloured = coloured_pixels(&frame);
        assert!(coloured > 120, "frame {k}: the runner is seen in {coloured} coloured pixels");
    }
}

#[test]
fn the_legend_takes_a_clear_corner_and_leaves_the_rest_of_the_picture_alone() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (plain, legend) = (dir.path().join("plain.png"), dir.path().join("legend.png"));
    let args = |out: &Path| {
        ["render", "--library", "assets/mocap/bandai", "--path", "door", "--size", "960x540", "--out"]
            .into_iter()
            .map(String::from)
            .chain([arg(out).to_string()])
            .collect::<Vec<String>>()
    };
    ok(&footfall(&args(&plain).iter().map(String::as_str).collect::<Vec<_>>()));
    let mut with = args(&legend);
    with.push("--legend".into());
    ok(&footfall(&with.iter().map(String::as_str).collect::<Vec<_>>()));
    let (plain, legend) = (image::open(&plain).expect("PNG").to_rgb8(), image::open(&legend).expect("PNG").to_rgb8());
    // The legend's box is near white; the ground and everything on it is darker.
    let whiteish = |img: &image::RgbImage, x0: u32, y0: u32| {
        let (w, h) = (200, 160);
        let white = (x0..x0 + w)
            .flat_map(|x| (y0..y0 + h).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0.iter().all(|&c| c > 240))
            .count();
        white as f32 / (w * h) as f32
    };
    // On `door` the character stands in the lower right at the start: the legend goes to the upper right.
    let (top_right, bottom_right) = (whiteish(&legend, 750, 10), whiteish(&legend, 750, 370));
    assert!(top_right > 0.5, "the legend's box fills {top_right} of the upper right corner");
    assert!(bottom_right < 0.05 && whiteish(&plain, 750, 10) < 0.05, "no box where there is no legend");
    // Outside its corner the picture is the same pixel for pixel.
    let changed_elsewhere =
        plain.enumerate_pixels().filter(|&(x, y, p)| !(x >= 600 && y < 300) && legend.get_pixel(x, y) != p).count();
    assert_eq!(changed_elsewhere, 0, "the legend changed pixels outside its corner");
}
