//! Contacts and steps of many captures as JSON lines, to compare with an independent reference
//! (`scripts/contacts_reference.py`, `scripts/compare_contacts.py`) and to check a walking library is unchanged.
//!
//! `cargo run --release --example gaits -- ../shared/data/mocap/bandai-run/*.bvh > out/rust.jsonl`
//! (`--fixed` first: the walking threshold at every pace, as before issue 31.)
//!
//! Each line: `{"file", "frames", "max_pace_mps", "left", "right", "steps", "walk", "run", "no_support", "cut_off",
//! "step_speeds", "step_durations", "step_gaits"}` (contacts as `[start, end)` frame pairs; max_pace_mps the pelvis's ground speed averaged as the
//! contact detection averages it, its highest).

use std::path::PathBuf;

use footfall::motion::contact::body_pace;
use footfall::motion::steps::{Gait, StepParams, extract_steps};
use footfall::motion::take::{LoadOptions, Take};

fn main() -> anyhow::Result<()> {
    let mut options = LoadOptions::default();
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().is_some_and(|a| a == "--fixed") {
        args.remove(0);
        options.contact.pace_from_mps = f32::INFINITY;
    }
    if args.first().is_some_and(|a| a == "--pace-from") && args.len() > 1 {
        options.contact.pace_from_mps = args[1].parse()?;
        args.drain(..2);
    }
    for path in args.into_iter().map(PathBuf::from) {
        let take = Take::load(&path, &options)?;
        let x = extract_steps(&take, 0, &StepParams::default());
        let pelvis = take.poses.track(take.feet.pelvis);
        // Per piece of motion, as contact detection reads it: a dropped jump is no pace.
        let pace: Vec<f32> = take
            .segments
            .iter()
            .flat_map(|s| body_pace(&pelvis[s.start..s.end], take.clip.frame_time_s, &options.contact))
            .collect();
        let spans = |i: usize| take.contacts[i].iter().map(|c| [c.start, c.end]).collect::<Vec<_>>();
        let count = |g: Gait| x.steps.iter().filter(|s| s.gait == g).count();
        let line = serde_json::json!({
            "file": path.file_name().map(|n| n.to_string_lossy().into_owned()),
            "frames": take.poses.frame_count(),
            "max_pace_mps": pace.iter().copied().fold(0.0f32, f32::max),
            "left": spans(0),
            "right": spans(1),
            "steps": x.steps.len(),
            "walk": count(Gait::Walk),
            "run": count(Gait::Run),
            "no_support": x.no_support,
            "cut_off": x.cut_off,
            "step_speeds": x.steps.iter().map(|s| (s.speed_mps() * 100.0).round() / 100.0).collect::<Vec<_>>(),
            "step_durations": x.steps.iter().map(|s| (s.duration_s() * 1000.0).round() / 1000.0).collect::<Vec<_>>(),
            "step_gaits": x.steps.iter().map(|s| s.gait.index()).collect::<Vec<_>>(),
        });
        println!("{line}");
    }
    Ok(())
}
