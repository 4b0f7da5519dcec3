//! The viewer's files: dialogs, dropped files, captures added, the path saved and loaded, and the picture and walk
//! exported.

use super::*;

/// What the output section writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SaveKind {
    /// The view, interface included, as PNG.
    Screenshot,
    /// The walk on the character, as GLB.
    Glb,
    /// The walk on the captures' skeleton, as BVH.
    Bvh,
}

impl SaveKind {
    /// All of them, in the order of the output section's file fields.
    pub const ALL: [SaveKind; 3] = [SaveKind::Screenshot, SaveKind::Glb, SaveKind::Bvh];

    /// What it is, for the panel.
    pub fn label(self) -> &'static str {
        match self {
            SaveKind::Screenshot => "screenshot",
            SaveKind::Glb => "walk GLB",
            SaveKind::Bvh => "walk BVH",
        }
    }

    /// Where it is written until the user chooses another file.
    pub fn default_file(self) -> &'static str {
        match self {
            SaveKind::Screenshot => "out/view.png",
            SaveKind::Glb => "out/walk.glb",
            SaveKind::Bvh => "out/walk.bvh",
        }
    }

    fn extension(self) -> &'static str {
        match self {
            SaveKind::Screenshot => "png",
            SaveKind::Glb => "glb",
            SaveKind::Bvh => "bvh",
        }
    }

    /// Its place among the output section's file fields.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a file dialog is opened for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DialogKind {
    /// BVH files for the library.
    Captures,
    /// A folder of BVH files for the library.
    CaptureFolder,
    /// A glTF character.
    Character,
    /// A path JSON file to load.
    PathFile,
    /// A file to save to.
    Save(SaveKind),
}

/// What a file dialog was opened for, and what was chosen.
pub enum Dialog {
    /// BVH files or a folder for the library.
    Captures(Vec<PathBuf>),
    /// A glTF character.
    Character(Option<PathBuf>),
    /// A path JSON file to load.
    PathFile(Option<PathBuf>),
    /// A file to save to.
    Save(SaveKind, Option<PathBuf>),
}

impl Viewer {
    /// Opens a native file dialog on a worker thread (where the desktop offers none, the fields still work).
    pub fn open_dialog(&mut self, what: DialogKind) {
        if self.dialog_job.is_some() {
            return;
        }
        self.status = "waiting for the file dialog… (if none opens, type the path in the field)".into();
        let save_start = match what {
            DialogKind::Save(kind) => Some(save_dialog_start(&self.save_fields[kind.index()], kind)),
            _ => None,
        };
        self.dialog_job = Some(Job::spawn(move || match what {
            DialogKind::Captures => Dialog::Captures(
                rfd::FileDialog::new().add_filter("BVH", &["bvh", "BVH"]).pick_files().unwrap_or_default(),
            ),
            DialogKind::CaptureFolder => Dialog::Captures(rfd::FileDialog::new().pick_folder().into_iter().collect()),
            DialogKind::Character => {
                Dialog::Character(rfd::FileDialog::new().add_filter("glTF", &["glb", "gltf"]).pick_file())
            }
            DialogKind::PathFile => {
                Dialog::PathFile(rfd::FileDialog::new().add_filter("path JSON", &["json"]).pick_file())
            }
            DialogKind::Save(kind) => {
                let mut dialog = rfd::FileDialog::new()
                    .set_title(format!("save the {}", kind.label()))
                    .add_filter(kind.label(), &[kind.extension()])
                    .set_can_create_directories(true);
                if let Some((dir, name)) = save_start {
                    dialog = dialog.set_directory(dir).set_file_name(name);
                }
                Dialog::Save(kind, dialog.save_file())
            }
        }));
    }

    /// Acts on what a file dialog returned (the worker thread's answer; tests pass one in).
    pub fn dialog_chosen(&mut self, dialog: Dialog) {
        match dialog {
            Dialog::Captures(files) if !files.is_empty() => {
                for f in files {
                    self.add_capture(f);
                }
            }
            Dialog::Character(Some(file)) => self.choose_character(file),
            Dialog::PathFile(Some(file)) => {
                self.path_file = file.display().to_string();
                self.load_path_file();
            }
            Dialog::Save(kind, Some(mut file)) => {
                // The dialog asked before replacing the file it returned, so that one may be written over.
                if file.extension().is_none() {
                    file.set_extension(kind.extension());
                } else {
                    self.may_overwrite.push(file.clone());
                }
                self.save_fields[kind.index()] = file.display().to_string();
                self.save(kind);
            }
            _ => self.status = "no file chosen (where no dialog opens, type the file in the field)".into(),
        }
    }

    /// Opens a file dropped onto the window with the loader its field uses: a folder or `.bvh` file joins the
    /// library, a `.glb`/`.gltf` file becomes the character (on trial, as when picked), a `.json` file is loaded as
    /// the path. Anything else is refused with a message saying what can be dropped.
    pub fn drop_file(&mut self, file: PathBuf) {
        let extension = file.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        match extension.as_deref() {
            _ if file.is_dir() => {
                self.bvh_field = file.display().to_string();
                self.add_capture(file);
            }
            Some("bvh") => {
                self.bvh_field = file.display().to_string();
                self.add_capture(file);
            }
            Some("glb" | "gltf") => {
                self.character_field = file.display().to_string();
                self.choose_character(file);
            }
            Some("json") => {
                self.path_file = file.display().to_string();
                self.load_path_file();
            }
            _ if !file.exists() => self.error = Some(format!("{}: no such file or folder", file.display())),
            _ => {
                self.error = Some(format!(
                    "{}: not a file the viewer opens; drop BVH files or folders of them (library), a glTF/GLB \
                     character or a path JSON file",
                    file.display()
                ))
            }
        }
    }

    /// Adds a BVH file or folder to the library's sources and rebuilds.
    pub fn add_capture(&mut self, path: PathBuf) {
        if !path.exists() {
            self.error = Some(format!("{}: no such file or folder", path.display()));
            return;
        }
        let same = |a: &std::path::Path| a == path || a.canonicalize().ok() == path.canonicalize().ok();
        // A bundled data set's folder ticks its box rather than adding its steps a second time.
        if let Some(bundled) = self.setup.datasets.iter_mut().find(|d| same(&d.1)) {
            bundled.2 = true;
        } else if !self.setup.extra.iter().any(|e| same(e)) {
            self.setup.extra.push(path);
        }
        self.library_changed();
    }

    /// Loads the path file named in the field.
    pub fn load_path_file(&mut self) {
        let now = self.now();
        match crate::planning::path::PathFile::load(std::path::Path::new(&self.path_file)) {
            Ok(path) => self.replace_path(&path, now),
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Saves the drawn path to the file named in the field.
    pub fn save_path_file(&mut self) {
        match self.write_path_file() {
            Ok(()) => self.status = format!("path saved to {}", self.path_file),
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn write_path_file(&self) -> Result<(), JobError> {
        let path = self.state.path()?;
        crate::planning::path::PathFile::save(&path, std::path::Path::new(&self.path_file)).map_err(Error::from)?;
        Ok(())
    }

    /// Saves what `kind` names to the file in its field. An existing file this session did not write and the user
    /// did not choose in a save dialog is replaced only on a second press, so nothing is overwritten unasked.
    pub fn save(&mut self, kind: SaveKind) {
        if kind != SaveKind::Screenshot && self.fitted.is_none() {
            self.error = Some(JobError::NothingToExport.to_string());
            return;
        }
        let field = self.save_fields[kind.index()].trim();
        if field.is_empty() {
            self.error = Some(format!("no file for the {}: type one in its field or press …", kind.label()));
            return;
        }
        let file = PathBuf::from(field);
        let asked = self.overwrite_asked.take();
        if file.exists() && !self.may_overwrite.contains(&file) && asked.as_ref() != Some(&(kind, file.clone())) {
            self.overwrite_asked = Some((kind, file));
            return;
        }
        match kind {
            // The window draws and writes it at the end of the frame, then reports through `saved`.
            SaveKind::Screenshot => self.screenshot_wanted = Some(file),
            SaveKind::Glb | SaveKind::Bvh => {
                let written = self.export_to(kind == SaveKind::Bvh, &file);
                self.saved(kind, &file, written);
            }
        }
    }

    /// Reports a save: the status says where it went, and the file may be written over again without asking.
    pub fn saved(&mut self, kind: SaveKind, file: &std::path::Path, result: Result<(), impl std::fmt::Display>) {
        match result {
            Ok(()) => {
                self.status = format!("{} written to {}", kind.label(), file.display());
                self.error = None;
                if !self.may_overwrite.iter().any(|f| f == file) {
                    self.may_overwrite.push(file.to_path_buf());
                }
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Writes the current walk as GLB on the character, or as BVH on the skeleton of the data set that gave most of
    /// its steps, to `file` (atomically).
    fn export_to(&self, bvh: bool, file: &std::path::Path) -> Result<(), JobError> {
        let Some(f) = &self.fitted else { return Err(JobError::NothingToExport) };
        let written = if bvh {
            crate::walk::export::bvh_on_most_used_skeleton(&self.library, &f.plan, &Default::default())
                .and_then(|(w, _)| crate::walk::export::write_bvh(&w, crate::walk::export::BvhUnits::M, file))
        } else {
            crate::walk::export::write_glb(&f.character, &f.walk, file)
        };
        Ok(written.map_err(Error::from)?)
    }
}

/// Where a save dialog opens: the field's folder (or the working folder, while that does not exist yet; portals want
/// an absolute one) and its file name, or the kind's default name.
fn save_dialog_start(field: &str, kind: SaveKind) -> (PathBuf, String) {
    let field = std::path::Path::new(field.trim());
    let default = std::path::Path::new(kind.default_file());
    let name = field.file_name().or(default.file_name()).map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let folder = field.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let dir = folder.canonicalize().or_else(|_| std::env::current_dir()).unwrap_or_else(|_| folder.to_path_buf());
    (dir, name)
}
