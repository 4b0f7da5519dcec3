//! The commands, one module each, and what they share: the library, path and capture-reading options, loading a
//! library with a progress bar, printing the session's notes, and telling bad input (exit code 2) from other
//! failures (exit code 1).

pub mod evaluate;
pub mod experiment;
pub mod extract;
pub mod fit;
pub mod hints;
pub mod plot_steps;
#[cfg(feature = "render")]
pub mod render;
pub mod resynth;
#[cfg(feature = "render")]
pub mod view;
pub mod walk;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::Args;
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use footfall::Error;
use footfall::motion::contact::ContactParams;
use footfall::motion::feet::FeetOverride;
use footfall::motion::library::{BuildOptions, Library};
use footfall::motion::take::LoadOptions;
use footfall::motion::units::{Units, UpAxis};
use footfall::planning::Method;
use footfall::planning::path::{PathFile, all_builtin_names};
use footfall::session::{LibrarySource, Note, Rig};

/// A request the command line cannot act on, though every argument parsed.
#[derive(Debug, thiserror::Error)]
pub enum Usage {
    /// `walk` with no output asked for.
    #[error("nothing to do: give {give}")]
    NothingToDo {
        /// The options that would give it something to do.
        give: &'static str,
    },
    /// `render` with nowhere to write.
    #[cfg(feature = "render")]
    #[error("nothing to write: give --out FRAME.png, --out-dir DIR (with --frames), --gif FILE or --apng FILE")]
    NothingToWrite,
    /// `extract --out` where no capture gave a step.
    #[error("{}: not saved: no capture gave any steps (each file's warnings above say why; check --contact-speed)", .0.display())]
    EmptyLibrary(PathBuf),
    /// Two outputs of one command on the same file: only the last written would be kept.
    #[error("{first} and {second} both name {file}: give each output its own file")]
    SameOutput {
        /// The options, as typed.
        first: &'static str,
        /// See `first`.
        second: &'static str,
        /// The file.
        file: PathBuf,
    },
    /// An output whose name ends in another format's extension than the one written (a PNG under `.jpg`).
    #[error("{}: {option} writes {format}: give a file ending in .{extension}", file.display())]
    Extension {
        /// The option, as typed.
        option: &'static str,
        /// The file.
        file: PathBuf,
        /// The format written, as people name it (PNG).
        format: &'static str,
        /// Its extension, lower case (png).
        extension: &'static str,
    },
}

/// Refuses an output named for another format than the one `option` writes (a PNG written under a `.jpg` name would
/// not open as what its name says); any case of the extension is taken.
pub fn check_format(
    option: &'static str,
    file: Option<&Path>,
    format: &'static str,
    extension: &'static str,
) -> anyhow::Result<()> {
    let Some(file) = file else { return Ok(()) };
    let ext = file.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    if ext.as_deref() != Some(extension) {
        anyhow::bail!(Usage::Extension { option, file: file.to_path_buf(), format, extension });
    }
    Ok(())
}

/// Refuses, before any work, outputs (option name, file) that name one file twice or cannot be written: a command
/// that plans and stitches and then fails on its second output would leave its first written, and two outputs on
/// one file would keep only the one written last.
pub fn check_outputs(outputs: &[(&'static str, Option<&Path>)]) -> anyhow::Result<()> {
    let given: Vec<(&'static str, &Path)> = outputs.iter().filter_map(|(name, file)| Some((*name, (*file)?))).collect();
    // The folder as the file system resolves it (`..`, symbolic links), where it exists, with the file's name.
    let key = |p: &Path| {
        let parent = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        match (std::fs::canonicalize(parent), p.file_name()) {
            (Ok(dir), Some(name)) => dir.join(name),
            _ => std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()),
        }
    };
    for (i, (first, a)) in given.iter().enumerate() {
        if let Some((second, _)) = given[i + 1..].iter().find(|(_, b)| key(a) == key(b)) {
            anyhow::bail!(Usage::SameOutput { first, second, file: a.to_path_buf() });
        }
    }
    for (_, file) in given {
        footfall::files::check_writable(file)?;
    }
    Ok(())
}

/// True when the user's input is at fault: a bad file, path or library, or a [`Usage`] error.
pub fn is_bad_input(e: &anyhow::Error) -> bool {
    // Each layer's error may arrive on its own (a `?` straight from the planning layer), not wrapped in the crate's.
    e.is::<Usage>()
        || e.downcast_ref::<Error>().is_some_and(Error::is_bad_input)
        || e.downcast_ref::<footfall::motion::Error>().is_some_and(footfall::motion::Error::is_bad_input)
        || e.downcast_ref::<footfall::planning::Error>().is_some_and(footfall::planning::Error::is_bad_input)
        || e.downcast_ref::<footfall::walk::Error>().is_some_and(footfall::walk::Error::is_bad_input)
        || e.downcast_ref::<footfall::files::FileError>().is_some_and(footfall::files::FileError::is_bad_input)
}

/// Prints a session note on stderr.
pub fn print_note(note: Note) {
    eprintln!("{}: {note}", note.level());
}

/// Where steps come from, for the commands that plan.
#[derive(Args, Clone)]
pub struct LibraryArgs {
    /// A saved library, or BVH files or folders; default: the bundled assets/mocap, with the bundled running
    /// captures (assets/running) beside them where the path runs past 2.1 m/s somewhere.
    #[arg(long, num_args = 1..)]
    pub library: Vec<PathBuf>,
}

impl LibraryArgs {
    /// The library the inputs name, captures read as `read` says.
    pub fn load(&self, read: &ReadArgs) -> Result<Library, Error> {
        self.load_from(LibrarySource::of(&self.library)?, read)
    }

    /// The library to plan `path` with: the inputs', or by default the bundled walking captures, and the bundled
    /// running ones beside them where the path is fast enough to run ([`footfall::assets::needs_running`]).
    pub fn load_for(&self, read: &ReadArgs, path: &footfall::planning::path::Path) -> Result<Library, Error> {
        if !self.library.is_empty() || !footfall::assets::needs_running(path) {
            return self.load(read);
        }
        let assets = footfall::assets::current();
        // Said, since the library is then not the one `extract` and a walking path use.
        let run_from = footfall::planning::gait::RUN_FROM_MPS;
        eprintln!("note: the path runs past {run_from} m/s: the bundled running captures join the walking ones");
        self.load_from(LibrarySource::captures(&[assets.mocap()?, assets.running()?])?, read)
    }

    fn load_from(&self, source: LibrarySource, read: &ReadArgs) -> Result<Library, Error> {
        let (library, skipped) = load_library(&source, read)?;
        // The user's own captures say what went wrong reading them (a wrong --units, a file --skip-bad passed
        // over), as `extract` does; otherwise the only sign is a plan that cannot keep up. The bundled ones are
        // known and would only repeat themselves on every run.
        if matches!(source, LibrarySource::Captures(_)) && !self.library.is_empty() {
            print_reading_warnings(&library, &skipped);
        }
        Ok(library)
    }
}

/// Prints on stderr the files a library build skipped and what reading each capture warned about, with the flag
/// hints.
pub fn print_reading_warnings(library: &Library, skipped: &[String]) {
    for skipped in skipped {
        eprintln!("warning: skipped {skipped}");
    }
    for src in &library.sources {
        for warning in &src.warnings {
            eprintln!("warning: {}: {}", src.path.display(), hints::warning_words(warning));
        }
    }
}

/// The character walked and how its bones are mapped, for the commands that stitch one.
#[derive(Args, Clone)]
pub struct CharacterArgs {
    /// A rigged glTF/GLB character; default: the bundled CesiumMan.
    #[arg(long)]
    pub character: Option<PathBuf>,
    /// A JSON bone map for the character (`{"names": {"left_foot": "..."}, "indices": {"hips": 0}}`); default:
    /// `<character>.bonemap.json` beside it, else found by name.
    #[arg(long)]
    pub bone_map: Option<PathBuf>,
}

impl CharacterArgs {
    /// The character these options name (else the bundled one), mapped by the bone map, its warnings printed.
    pub fn load(&self) -> Result<Rig, Error> {
        Rig::load(self.character.as_deref(), self.bone_map.as_deref(), &mut print_note)
    }
}

/// `--path`'s help: the built-ins by name.
pub fn path_help() -> String {
    format!("A built-in path ({}) or a path JSON file", all_builtin_names().collect::<Vec<_>>().join(", "))
}

/// The path to walk, for the commands that start from the line.
#[derive(Args, Clone)]
pub struct PathArgs {
    #[arg(long, default_value = "line", help = path_help())]
    pub path: String,
}

impl PathArgs {
    /// The built-in path by that name, else the path file.
    pub fn resolve(&self) -> Result<footfall::planning::path::Path, Error> {
        resolve_path(&self.path)
    }
}

/// The built-in path by this name, else the path file.
pub fn resolve_path(name_or_file: &str) -> Result<footfall::planning::path::Path, Error> {
    Ok(PathFile::resolve(name_or_file)?)
}

/// A parser for a value named from `names` (each with its help line, as `--help` lists them), read with the type's
/// own `FromStr`: the core names its choices and parses them, and only the command line knows clap.
pub fn named<T>(names: impl IntoIterator<Item = (&'static str, &'static str)>) -> impl TypedValueParser<Value = T>
where
    T: std::str::FromStr<Err = String> + Clone + Send + Sync + 'static,
{
    let names: Vec<(&str, &str)> = names.into_iter().collect();
    let canonical = names.iter().map(|(n, _)| *n).collect::<Vec<_>>();
    PossibleValuesParser::new(names.into_iter().map(|(n, help)| PossibleValue::new(n).help(help))).try_map(
        move |given: String| {
            // Matched ignoring case where the flag allows it; parsed as the name it matched.
            let name = canonical.iter().find(|n| n.eq_ignore_ascii_case(&given)).copied().unwrap_or(given.as_str());
            name.parse::<T>()
        },
    )
}

/// Every planner's name and what it does, for `--method`.
pub fn methods() -> impl TypedValueParser<Value = Method> {
    named(Method::all().iter().map(|m| (m.name(), m.spec().about)))
}

/// How captures are read.
#[derive(Args, Clone)]
pub struct ReadArgs {
    /// Length unit of the files; inferred from the skeleton by default.
    #[arg(long, ignore_case = true, value_parser = named::<Units>(Units::ALL.map(|u| (u.name(), u.about()))))]
    pub units: Option<Units>,
    /// Up axis of the files; inferred from where the legs point by default.
    #[arg(long, ignore_case = true, value_parser = named::<UpAxis>(UpAxis::ALL.map(|a| (a.name(), a.about()))))]
    pub up: Option<UpAxis>,
    /// Left ankle joint name, where the automatic search fails.
    #[arg(long)]
    pub left_foot: Option<String>,
    /// Left toe joint name.
    #[arg(long)]
    pub left_toe: Option<String>,
    /// Right ankle joint name.
    #[arg(long)]
    pub right_foot: Option<String>,
    /// Right toe joint name.
    #[arg(long)]
    pub right_toe: Option<String>,
    /// A foot slower than this is on the ground, m/s.
    #[arg(long, default_value_t = ContactParams::default().speed_threshold_mps)]
    pub contact_speed: f32,
    /// Skip unreadable files with a warning instead of stopping.
    #[arg(long)]
    pub skip_bad: bool,
}

impl ReadArgs {
    /// The options steps are cut with.
    pub fn build_options(&self) -> BuildOptions {
        BuildOptions {
            load: LoadOptions {
                units: self.units,
                up: self.up,
                feet: FeetOverride {
                    left_foot: self.left_foot.clone(),
                    left_toe: self.left_toe.clone(),
                    right_foot: self.right_foot.clone(),
                    right_toe: self.right_toe.clone(),
                },
                contact: ContactParams { speed_threshold_mps: self.contact_speed, ..ContactParams::default() },
                ..LoadOptions::default()
            },
            skip_bad: self.skip_bad,
            ..BuildOptions::default()
        }
    }
}

/// Loads or builds a library, with a progress bar over the captures on a terminal; with why each file skipped was,
/// in the command line's words (its flag hints added).
pub fn load_library(source: &LibrarySource, read: &ReadArgs) -> Result<(Library, Vec<String>), Error> {
    let bar = match source {
        LibrarySource::Captures(files) if std::io::stderr().is_terminal() => {
            indicatif::ProgressBar::new(files.len() as u64)
        }
        _ => indicatif::ProgressBar::hidden(),
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let result = source.load(&read.build_options(), &|p: &Path| {
        bar.set_message(p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default());
        bar.inc(1);
    });
    bar.finish_and_clear();
    let (library, skipped) = result?;
    let said = skipped.iter().map(|e| format!("{e}{}", hints::motion_hint(e).unwrap_or_default())).collect();
    Ok((library, said))
}

/// `--mocap`, else the bundled data sets' folder.
pub fn mocap_or_default(mocap: Option<PathBuf>) -> Result<PathBuf, Error> {
    match mocap {
        Some(m) => Ok(m),
        None => footfall::assets::current().mocap(),
    }
}

/// The data sets under `mocap`: each subfolder holding BVH files, by name, plus everything together as "all". With
/// `warn` (the user's own captures), what reading them warned about is printed once, from "all", which reads every
/// file the data sets do.
pub fn dataset_libraries(mocap: &Path, read: &ReadArgs, warn: bool) -> Result<Vec<(String, Library)>, Error> {
    let mut out = Vec::new();
    for (name, folder) in footfall::assets::list_datasets(mocap)? {
        out.push((name, load_library(&LibrarySource::captures(&[folder])?, read)?.0));
    }
    let (all, skipped) = load_library(&LibrarySource::captures(&[mocap.to_path_buf()])?, read)?;
    if warn {
        print_reading_warnings(&all, &skipped);
    }
    out.push(("all".to_string(), all));
    Ok(out)
}

/// A file name for captions and tables: the last component, or nothing.
pub fn file_name(file: &Path) -> String {
    file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}
