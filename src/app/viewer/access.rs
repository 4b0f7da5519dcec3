//! What code outside the viewer (the command line's tests, pictures) reads of it and may set: the fields stay the
//! viewer's own, so the panel and the window are the only other code that touches them.

use std::path::{Path as FsPath, PathBuf};

use super::{Fitted, SaveKind, Viewer};
use crate::app::sources::LibrarySetup;
use crate::app::state::AppState;
use crate::motion::library::Library;
use crate::scene::camera::OrbitCamera;
use crate::walk::character::Character;

impl Viewer {
    /// The library planned with.
    pub fn library(&self) -> &Library {
        &self.library
    }

    /// Every refit's times so far, where the viewer was made to measure them ([`super::ViewerInputs::with_timings`]).
    pub fn refit_times(&self) -> &[super::RefitTimes] {
        self.timings.as_deref().unwrap_or_default()
    }

    /// Where the library comes from.
    pub fn setup(&self) -> &LibrarySetup {
        &self.setup
    }

    /// The same, to change what the next rebuild reads (then [`Viewer::library_changed`]).
    pub fn setup_mut(&mut self) -> &mut LibrarySetup {
        &mut self.setup
    }

    /// What the library holds, in one line.
    pub fn library_summary(&self) -> &str {
        &self.library_summary
    }

    /// The character walked.
    pub fn character(&self) -> &std::sync::Arc<Character> {
        &self.character
    }

    /// The file it was loaded from.
    pub fn character_file(&self) -> &FsPath {
        &self.character_file
    }

    /// Path editing, playback and layers.
    pub fn state(&self) -> &AppState {
        &self.state
    }

    /// The same, to edit.
    pub fn state_mut(&mut self) -> &mut AppState {
        &mut self.state
    }

    /// The camera.
    pub fn camera(&self) -> &OrbitCamera {
        &self.camera
    }

    /// The same, to move.
    pub fn camera_mut(&mut self) -> &mut OrbitCamera {
        &mut self.camera
    }

    /// The last refit's result.
    pub fn fitted(&self) -> Option<&Fitted> {
        self.fitted.as_ref()
    }

    /// The same, to pin what changes from run to run before a picture.
    pub fn fitted_mut(&mut self) -> Option<&mut Fitted> {
        self.fitted.as_mut()
    }

    /// The last thing done, as the status line says it.
    pub fn status(&self) -> &str {
        &self.status
    }

    /// The last error, shown until the next success.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Marks footprint `k` as under the cursor (its details shown), or none.
    pub fn set_hovered(&mut self, k: Option<usize>) {
        self.hovered = k;
    }

    /// Writes numbers beside the footprints, or not.
    pub fn set_step_numbers(&mut self, on: bool) {
        self.step_numbers = on;
    }

    /// The path file field.
    pub fn path_file(&self) -> &str {
        &self.path_file
    }

    /// Types `text` into the path file field.
    pub fn set_path_file(&mut self, text: String) {
        self.path_file = text;
    }

    /// The output section's file field for `kind`.
    pub fn save_field(&self, kind: SaveKind) -> &str {
        &self.save_fields[kind.index()]
    }

    /// Types `text` into the output section's file field for `kind`.
    pub fn set_save_field(&mut self, kind: SaveKind, text: String) {
        self.save_fields[kind.index()] = text;
    }

    /// A save waiting for a second press to replace an existing file: what and which file.
    pub fn overwrite_asked(&self) -> Option<&(SaveKind, PathBuf)> {
        self.overwrite_asked.as_ref()
    }

    /// A screenshot the panel asked for, not yet taken.
    pub fn screenshot_wanted(&self) -> Option<&FsPath> {
        self.screenshot_wanted.as_deref()
    }
}
