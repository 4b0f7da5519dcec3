//! Prints the steps cut from one capture: frames, sides, lengths and what was not kept.
//!
//! `cargo run --example steps -- assets/mocap/cmu-07/007_02.bvh`

use std::path::PathBuf;

use footfall::motion::steps::{StepParams, extract_steps};
use footfall::motion::take::{LoadOptions, Take};

fn main() -> anyhow::Result<()> {
    let path: PathBuf = std::env::args().nth(1).unwrap_or_else(|| "assets/mocap/cmu-07/007_02.bvh".into()).into();
    let take = Take::load(&path, &LoadOptions::default())?;
    let x = extract_steps(&take, 0, &StepParams::default());
    println!("{}: contacts L {:?}\n  R {:?}", path.display(), take.contacts[0], take.contacts[1]);
    for s in &x.steps {
        println!(
            "  {:>5} swing {:<5} frames {:>4}..{:<4} touchdown {:>4}  {:.2} s  length {:.2} m  turn {:+.0} deg",
            s.source,
            s.swing.name(),
            s.first_frame,
            s.end_frame,
            s.touchdown_frame,
            s.duration_s(),
            s.length_m(),
            s.turn().to_degrees()
        );
    }
    println!("  kept {}, cut off {}, no support {}", x.steps.len(), x.cut_off, x.no_support);
    Ok(())
}
