//! Prints one capture's foot contacts and a few joint tracks: a quick look at what contact detection sees.
//!
//! `cargo run --example contacts -- assets/mocap/cmu-07/007_02.bvh`

use std::path::PathBuf;

use footfall::motion::contact::speeds;
use footfall::motion::feet::Side;
use footfall::motion::take::{LoadOptions, Take};

fn main() -> anyhow::Result<()> {
    let path: PathBuf = std::env::args().nth(1).unwrap_or_else(|| "assets/mocap/cmu-07/007_02.bvh".into()).into();
    let take = Take::load(&path, &LoadOptions::default())?;
    let dt = take.clip.frame_time_s;
    let names = &take.clip.skeleton.names;
    println!(
        "{}: {} frames at {:.0} fps, units {}, segments {:?}",
        path.display(),
        take.poses.frame_count(),
        1.0 / dt,
        take.units,
        take.segments
    );
    for side in [Side::Left, Side::Right] {
        let foot = take.feet.foot(side);
        println!(
            "{} foot: ankle {} toe {:?} hip {}; contacts {:?}",
            side.name(),
            names[foot.ankle],
            foot.toe.map(|t| &names[t]),
            names[foot.hip],
            take.contacts[side.index()]
        );
    }
    println!("pelvis {}", names[take.feet.pelvis]);
    let every = (0.05 / dt).round().max(1.0) as usize;
    let track = |j: usize| take.poses.track(j);
    let (la, ra) = (track(take.feet.foot(Side::Left).ankle), track(take.feet.foot(Side::Right).ankle));
    let lt = take.feet.foot(Side::Left).toe.map(track).unwrap_or_else(|| la.clone());
    let rt = take.feet.foot(Side::Right).toe.map(track).unwrap_or_else(|| ra.clone());
    let (lsa, rsa, lst, rst) = (speeds(&la, dt), speeds(&ra, dt), speeds(&lt, dt), speeds(&rt, dt));
    let pelvis = track(take.feet.pelvis);
    println!("frame   t_s | pelvis x y z | L ankle y v | L toe y v | R ankle y v | R toe y v | contact L R");
    for f in (0..take.poses.frame_count()).step_by(every) {
        let c = |s: Side| if take.contacts[s.index()].iter().any(|c| c.contains(f)) { '#' } else { '.' };
        println!(
            "{f:5} {:5.2} | {:6.2} {:5.2} {:6.2} | {:5.3} {:5.2} | {:5.3} {:5.2} | {:5.3} {:5.2} | {:5.3} {:5.2} | {} {}",
            f as f32 * dt,
            pelvis[f].x,
            pelvis[f].y,
            pelvis[f].z,
            la[f].y,
            lsa[f],
            lt[f].y,
            lst[f],
            ra[f].y,
            rsa[f],
            rt[f].y,
            rst[f],
            c(Side::Left),
            c(Side::Right)
        );
    }
    Ok(())
}
