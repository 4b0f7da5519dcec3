//! The viewer's work on other threads, one slot per kind, and where a change of character stands. A character is
//! proven usable only by a walk stitched onto it (its legs must map), so choosing one goes through named states:
//! loading, on trial until a refit walks it, then adopted by the refit that walked it (or refused when that refit
//! fails). The refit carries the rig it tries, so a character loaded while it runs waits for the next refit.

use std::path::PathBuf;

use super::{Dialog, Fitted};
use crate::app::jobs::{Job, JobError, take_done};
use crate::app::sources::BuiltLibrary;
use crate::session::Rig;

/// Background work in flight and a character waiting for its trial.
pub(super) struct Background {
    refit: Option<Refit>,
    rebuild: Option<Job<Result<BuiltLibrary, JobError>>>,
    character: CharacterSwitch,
    dialog: Option<Job<Dialog>>,
}

/// A refit in flight, with the character on trial it walks (none: the current character).
struct Refit {
    job: Job<Result<Fitted, JobError>>,
    trial: Option<Trial>,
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

/// A finished refit and the trial character it walked, if any.
pub(super) type Refitted = (Result<Fitted, JobError>, Option<Trial>);

impl Background {
    /// Nothing running.
    pub(super) fn new() -> Self {
        Self { refit: None, rebuild: None, character: CharacterSwitch::Idle, dialog: None }
    }

    /// True while a refit, a rebuild or a character load runs (a file dialog waits on the user, not on work).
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

    /// True while a file dialog is open.
    pub(super) fn dialog_open(&self) -> bool {
        self.dialog.is_some()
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
    /// rig to walk.
    pub(super) fn start_refit(
        &mut self,
        current: impl FnOnce() -> Rig,
        spawn: impl FnOnce(Rig) -> Job<Result<Fitted, JobError>>,
    ) {
        let trial = match std::mem::replace(&mut self.character, CharacterSwitch::Idle) {
            CharacterSwitch::OnTrial(trial) => Some(trial),
            other => {
                self.character = other;
                None
            }
        };
        let rig = trial.as_ref().map_or_else(current, |(_, rig)| rig.clone());
        self.refit = Some(Refit { job: spawn(rig), trial });
    }

    /// The refit's result and the trial character it walked, once it has ended.
    pub(super) fn take_refitted(&mut self) -> Option<Refitted> {
        let done = self.refit.as_ref()?.job.ended()?;
        let trial = self.refit.take().and_then(|r| r.trial);
        Some((done.and_then(|r| r), trial))
    }

    /// Opens a file dialog, unless one is open.
    pub(super) fn start_dialog(&mut self, job: Job<Dialog>) {
        self.dialog.get_or_insert(job);
    }

    /// What the user chose in the dialog, once it has closed.
    pub(super) fn take_dialog(&mut self) -> Option<Result<Dialog, JobError>> {
        take_done(&mut self.dialog)
    }
}
