//! Mutated captures never panic the reader or the step pipeline: each gives steps or an error.
//! (A quick deterministic stand-in for fuzzing; the hardening issue adds cargo-fuzz targets.)

use footfall::motion::library::{FileResult, Library};
use footfall::motion::steps::{StepParams, extract_steps};
use footfall::motion::take::{LoadOptions, Take};

/// xorshift64*: deterministic, so a failure reproduces.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: &[&[u8]] = &[
    b"{",
    b"}",
    b"JOINT x",
    b"End Site",
    b"OFFSET",
    b"CHANNELS 3",
    b"Xrotation",
    b"-1e30",
    b"1e38",
    b"nan",
    b"0",
    b"\n",
    b" ",
    b"MOTION",
    b"Frames: 1",
    b"-",
    b".",
];

fn mutate(rng: &mut Rng, original: &[u8]) -> Vec<u8> {
    let mut bytes = original.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(bytes.len());
        match rng.below(5) {
            0 => {
                bytes.remove(at.min(bytes.len().saturating_sub(1)));
            }
            1 => bytes.insert(at, rng.next() as u8),
            2 => bytes.splice(at..at, TOKENS[rng.below(TOKENS.len())].iter().copied()).for_each(drop),
            3 => bytes.truncate(at),
            _ => {
                let len = rng.below(64).min(bytes.len() - at);
                let chunk: Vec<u8> = bytes[at..at + len].to_vec();
                let to = rng.below(bytes.len());
                bytes.splice(to..to, chunk).for_each(drop);
            }
        }
        if bytes.is_empty() {
            break;
        }
    }
    bytes
}

#[test]
fn mutated_files_give_steps_or_errors() {
    let root = crate::common::root();
    let seeds = [
        root.join("tests/bvh_good_tiny.bvh"),
        root.join("assets/mocap/bandai/dataset-2_walk-turn-left_normal_001.bvh"),
    ];
    let mut rng = Rng(0x5eed_f00f_ba11);
    let (mut ok, mut failed) = (0, 0);
    for seed in &seeds {
        let original = std::fs::read(seed).unwrap();
        let rounds = if original.len() < 10_000 { 3000 } else { 150 };
        for _ in 0..rounds {
            let bytes = mutate(&mut rng, &original);
            match Take::from_bytes(&bytes, seed, &LoadOptions::default()) {
                Ok(take) => {
                    let extraction = extract_steps(&take, 0, &StepParams::default());
                    let (lib, _) = Library::from_results(
                        vec![FileResult { path: seed.clone(), outcome: Ok((take, extraction)) }],
                        false,
                    )
                    .unwrap();
                    let bytes = lib.to_bytes();
                    assert_eq!(Library::from_bytes(&bytes, seed).unwrap(), lib);
                    ok += 1;
                }
                Err(e) => {
                    assert!(!e.to_string().is_empty());
                    failed += 1;
                }
            }
        }
    }
    eprintln!("{ok} loaded, {failed} refused");
    // Both outcomes are exercised, or the mutations are too gentle or too harsh to test anything.
    assert!(ok > 50 && failed > 500, "{ok} loaded, {failed} refused");
}
