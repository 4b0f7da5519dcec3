//! The viewer's work on other threads (a refit, a rebuild of the library, loading a character), one slot per kind,
//! and where a change of character stands. A character is
//! proven usable only by a walk stitched onto it (its legs must map), so choosing one goes through named states:
//! loading, on trial until a refit walks it, then adopted by the refit that walked it (or refused when that refit
//! fails). The refit carries the rig it tries, so a character loaded while it runs waits for the next refit.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

use super::fitted::Fitted;
use crate::app::jobs::{Job, JobError, take_done};
use crate::app::sources::BuiltLibrary;
use crate::session::Rig;
use crate::walk::metrics::WalkMetrics;

/// Background work in flight and a character waiting for its trial.
pub(super) struct Background {
    refit: Option<Refit>,
    rebuild: Option<Job<Result<BuiltLibrary, JobError>>>,
    character: CharacterSwitch,
}

/// A refit in flight, with the character on trial it walks (none: the current character).
struct Refit {
    job: Job<Result<Refined, JobError>>,
    trial: Option<Trial>,
    /// Its first walk, sent unmeasured before its answer (never on trial: a character is adopted by the final walk
    /// only), with whether the planner is still refining it.
    first: Option<Receiver<(Fitted, bool)>>,
    /// True once the first walk was taken: the refit is only refining or measuring it, and a newer edit may cancel
    /// it.
    first_taken: bool,
    /// Set when its walk is no longer wanted.
    cancelled: Arc<AtomicBool>,
}

/// A refit's answer.
pub(super) enum Refined {
    /// The final walk.
    Walk(Box<Fitted>),
    /// The measures of the last walk sent, which it was sent without.
    FirstStands(WalkMetrics),
    /// Cancelled: nobody is listening.
    Cancelled,
}

/// What a refit with no character on trial gets to send its first walk early (unmeasured, and whether it is still
/// refining it) and to learn that it is no longer wanted.
pub(super) struct FirstWalk {
    pub(super) send: Sender<(Fitted, bool)>,
    pub(super) cancelled: Arc<AtomicBool>,
}

/// A loaded character not yet adopted: its file and rig.
pub(super) type Trial = (PathBuf, Rig);

/// Where a change of character stands.
enum CharacterSwitch {
    /// None asked.
    Idle,
    /// Its file is being read and its bones mapped.
    Loading(Job<Result<Trial, JobError>>),
    /// Loaded; the next refit walks it.
    OnTrial(Trial),
}

/// A finished refit and the trial character it walked, if any: its walk, or the measures of the first walk it sent
/// and the viewer took, which stands.
pub(super) type Refitted = (Result<Refined, JobError>, Option<Trial>);

impl Background {
    /// Nothing running.
    pub(super) fn new() -> Self {
        Self { refit: None, rebuild: None, character: CharacterSwitch::Idle }
    }

    /// True while a refit, a rebuild or a character load runs.
    pub(super) fn busy(&self) -> bool {
        self.refit.is_some() || self.rebuild.is_some() || matches!(self.character, CharacterSwitch::Loading(_))
    }

    /// True while a refit runs.
    pub(super) fn refitting(&self) -> bool {
        self.refit.is_some()
    }

    /// True while the library is being rebuilt.
    pub(super) fn rebuilding(&self) -> bool {
        self.rebuild.is_some()
    }

    /// Starts rebuilding the library.
    pub(super) fn start_rebuild(&mut self, job: Job<Result<BuiltLibrary, JobError>>) {
        self.rebuild = Some(job);
    }

    /// The rebuilt library, once the rebuild has ended.
    pub(super) fn take_rebuilt(&mut self) -> Option<Result<BuiltLibrary, JobError>> {
        take_done(&mut self.rebuild).map(|done| done.and_then(|r| r))
    }

    /// Starts loading a character; one on trial is dropped for it.
    pub(super) fn load_character(&mut self, job: Job<Result<Trial, JobError>>) {
        self.character = CharacterSwitch::Loading(job);
    }

    /// The loaded character, once loading has ended (the switch is idle again until [`Background::try_out`]).
    pub(super) fn take_loaded(&mut self) -> Option<Result<Trial, JobError>> {
        let CharacterSwitch::Loading(job) = &self.character else { return None };
        let done = job.ended()?;
        self.character = CharacterSwitch::Idle;
        Some(done.and_then(|r| r))
    }

    /// Puts a loaded character on trial: the next refit walks it.
    pub(super) fn try_out(&mut self, trial: Trial) {
        self.character = CharacterSwitch::OnTrial(trial);
    }

    /// Starts a refit on the character on trial if there is one, else on `current`: `spawn` makes the job from the
    /// rig to walk and, with no character on trial, the way to send a first walk early.
    pub(super) fn start_refit(
        &mut self,
        current: impl FnOnce() -> Rig,
        spawn: impl FnOnce(Rig, Option<FirstWalk>) -> Job<Result<Refined, JobError>>,
    ) {
        let trial = match std::mem::replace(&mut self.character, CharacterSwitch::Idle) {
            CharacterSwitch::OnTrial(trial) => Some(trial),
            other => {
                self.character = other;
                None
            }
        };
        let rig = trial.as_ref().map_or_else(current, |(_, rig)| rig.clone());
        let cancelled = Arc::new(AtomicBool::new(false));
        let (first, sender) = match trial {
            Some(_) => (None, None),
            None => {
                let (send, first) = channel();
                (Some(first), Some(FirstWalk { send, cancelled: Arc::clone(&cancelled) }))
            }
        };
        self.refit = Some(Refit { job: spawn(rig, sender), trial, first, first_taken: false, cancelled });
    }

    /// The newest walk the refit has sent unmeasured (its first, or the refined one after it), and whether it is
    /// still refining it.
    pub(super) fn take_first(&mut self) -> Option<(Fitted, bool)> {
        let refit = self.refit.as_mut()?;
        let newest = refit.first.as_ref()?.try_iter().last()?;
        refit.first_taken = true;
        Some(newest)
    }

    /// True while a refit runs whose first walk was taken: it is only refining or measuring that walk.
    pub(super) fn refining(&self) -> bool {
        self.refit.as_ref().is_some_and(|r| r.first_taken)
    }

    /// Stops the refit in flight: its answer is not wanted (its thread stops at the planner's next step).
    pub(super) fn cancel_refit(&mut self) {
        if let Some(refit) = self.refit.take() {
            refit.cancelled.store(true, Ordering::Relaxed);
        }
    }

    /// The refit's result and the trial character it walked, once it has ended. Its answer to a walk sent unmeasured
    /// is that walk's measures: where that walk was not taken yet, it is the answer, measured.
    pub(super) fn take_refitted(&mut self) -> Option<Refitted> {
        let done = self.refit.as_ref()?.job.ended()?;
        let refit = self.refit.take()?;
        let done = match done.and_then(|r| r) {
            Ok(Refined::FirstStands(metrics)) => {
                // Sent before the answer, so it is there unless it was taken.
                match refit.first.and_then(|f| f.try_iter().last()) {
                    Some((f, _)) => Ok(Refined::Walk(Box::new(Fitted { walk_metrics: Some(metrics), ..f }))),
                    None if refit.first_taken => Ok(Refined::FirstStands(metrics)),
                    None => Err(JobError::Lost),
                }
            }
            other => other,
        };
        Some((done, refit.trial))
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use glam::Vec3;

    use super::*;
    use crate::motion::skeleton::Skeleton;
    use crate::walk::character::Character;

    /// A one-joint rig labelled `name`: enough to tell rigs apart.
    fn rig(name: &str) -> Rig {
        let skeleton = Skeleton {
            names: vec!["Hips".into()],
            parents: vec![None],
            rest_translations: vec![Vec3::ZERO],
            end_sites: vec![None],
        };
        Rig { character: Arc::new(Character::from_skeleton(&skeleton, name)), map: Default::default() }
    }

    /// Starts a refit that fails; the rig it walks, by its label.
    fn failing_refit(jobs: &mut Background) -> PathBuf {
        let mut walked = PathBuf::new();
        jobs.start_refit(
            || rig("current"),
            |r, _| {
                walked = r.character.path.clone();
                Job::spawn(|| Err(JobError::NothingToExport))
            },
        );
        walked
    }

    /// Polls until `take` answers.
    fn wait<T>(mut take: impl FnMut() -> Option<T>) -> T {
        loop {
            if let Some(answer) = take() {
                break answer;
            }
            std::thread::yield_now();
        }
    }

    #[test]
    fn a_refit_walks_the_character_on_trial_and_hands_it_back_for_adoption() {
        let mut jobs = Background::new();
        assert!(!jobs.busy() && jobs.take_loaded().is_none() && jobs.take_refitted().is_none());
        jobs.load_character(Job::spawn(|| Ok((PathBuf::from("new.glb"), rig("new")))));
        assert!(jobs.busy(), "loading counts as work");
        let (file, loaded) = wait(|| jobs.take_loaded()).expect("loads");
        assert!(!jobs.busy() && jobs.take_loaded().is_none(), "answered once");
        jobs.try_out((file, loaded));
        // The refit walks the trial rig, not the current one; the walk fails here, so the rig comes back refused.
        assert_eq!(failing_refit(&mut jobs), PathBuf::from("new"));
        assert!(jobs.refitting() && jobs.busy());
        let (done, trial) = wait(|| jobs.take_refitted());
        assert!(done.is_err());
        assert_eq!(trial.map(|(f, _)| f), Some(PathBuf::from("new.glb")), "the trial it walked");
        // With nothing on trial, a refit walks the current character and hands nothing back.
        assert_eq!(failing_refit(&mut jobs), PathBuf::from("current"));
        assert!(wait(|| jobs.take_refitted()).1.is_none());
    }

    #[test]
    fn a_character_loaded_during_a_trial_waits_for_the_next_refit() {
        let mut jobs = Background::new();
        jobs.try_out((PathBuf::from("first.glb"), rig("first")));
        let (tx, rx) = std::sync::mpsc::channel::<()>();
        jobs.start_refit(
            || rig("current"),
            |_, _| Job::spawn(move || rx.recv().map_err(|_| JobError::Lost).and(Err(JobError::NothingToExport))),
        );
        jobs.try_out((PathBuf::from("second.glb"), rig("second")));
        tx.send(()).expect("the refit listens");
        let (_, trial) = wait(|| jobs.take_refitted());
        assert_eq!(trial.map(|(f, _)| f), Some(PathBuf::from("first.glb")), "the refit hands back the rig it walked");
        assert_eq!(failing_refit(&mut jobs), PathBuf::from("second"), "the second is tried next");
    }
}
