//! What every layer needs from the file system: one error for a file that cannot be read, written or used, writes
//! that never leave a half-written file, and serde's JSON errors as "line L, column C: problem".

use std::io::Write;
use std::path::{Path, PathBuf};

/// A file or folder that could not be read or written, or whose content cannot be used; it names the file.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// Input that parsed but cannot be used (no steps, unknown units, a bad library file, …).
    #[error("{}: {message}", path.display())]
    Input {
        /// The file at fault.
        path: PathBuf,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A file or folder could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The system's reason.
        message: String,
        /// True when the path was the user's input (missing or unreadable), false for an output that failed.
        is_input: bool,
    },
}

impl FileError {
    /// A bad-input error with a message.
    pub fn input(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        FileError::Input { path: path.into(), message: message.into() }
    }

    /// An input that could not be read.
    pub fn read(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        FileError::Io { path: path.into(), message: format!("cannot read: {e}"), is_input: true }
    }

    /// An output that could not be written.
    pub fn write(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        FileError::Io { path: path.into(), message: format!("cannot write: {e}"), is_input: false }
    }

    /// An output that could not be made, for a reason that is not the system's (`what` says it).
    pub fn output(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        FileError::Io { path: path.into(), message: message.into(), is_input: false }
    }

    /// True when the user's input is at fault (CLI exit code 2), false for an output that failed (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            FileError::Io { is_input, .. } => *is_input,
            FileError::Input { .. } => true,
        }
    }
}

/// Writes `bytes` to a temporary file next to `path` and renames it over `path`, so a failure never leaves a
/// half-written file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    // A missing output folder is made, as a user asking for out/x.png expects.
    let result = std::fs::create_dir_all(dir)
        .and_then(|_| std::fs::File::create(&tmp))
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        FileError::write(path, &e)
    })
}

/// Fails unless a file can be written at `path`: a scratch file is created and removed in its folder, or where
/// that folder does not exist yet, in the nearest one above it that does (which `write_atomically` would make the
/// rest in). Nothing is left behind, no folder made. Checked before a long job, so that a job with several outputs
/// does not write some and then fail on another.
pub fn check_writable(path: &Path) -> Result<(), FileError> {
    if path.is_dir() {
        // The user named a folder where a file goes: their input, not the system, is at fault.
        return Err(FileError::input(path, "is a folder: give a file name in it (e.g. out/walk.png)"));
    }
    let mut dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    while !dir.exists() {
        match dir.parent() {
            Some(up) if !up.as_os_str().is_empty() => dir = up,
            _ => {
                dir = Path::new(".");
                break;
            }
        }
    }
    if !dir.is_dir() {
        return Err(FileError::output(path, format!("cannot be made: {} is a file, not a folder", dir.display())));
    }
    let name = path.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let probe = dir.join(format!(".{name}.{}.probe", std::process::id()));
    std::fs::File::create(&probe).map_err(|e| FileError::write(path, &e))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// "line L, column C: problem", without serde's own trailing position; an empty file said so, not as "line 1,
/// column 0".
pub fn json_problem(e: &serde_json::Error) -> String {
    if e.is_eof() && e.line() == 1 && e.column() == 0 {
        return "the file is empty (a JSON object was expected)".into();
    }
    let message = e.to_string();
    let problem = message.rsplit_once(" at line ").map_or(message.as_str(), |(head, _)| head);
    format!("line {}, column {}: {problem}", e.line(), e.column())
}

/// The one of `names` nearest to a mistyped `word`, for a "did you mean": within two edits (a letter added, dropped,
/// changed or two swapped), fewer than a third of the word's letters, and nearer than any other.
pub fn closest_name<'a>(word: &str, names: &[&'a str]) -> Option<&'a str> {
    let word: Vec<char> = word.to_lowercase().chars().collect();
    let limit = (word.len() / 3).clamp(1, 2);
    let mut scored: Vec<(usize, &str)> =
        names.iter().map(|n| (edits(&word, &n.to_lowercase().chars().collect::<Vec<_>>()), *n)).collect();
    scored.sort();
    match scored.as_slice() {
        [(d, n), rest @ ..] if *d <= limit && rest.first().is_none_or(|(e, _)| e > d) => Some(n),
        _ => None,
    }
}

/// Edits from `a` to `b`: insertions, deletions, substitutions and swaps of neighbours (optimal string alignment).
fn edits(a: &[char], b: &[char]) -> usize {
    let (n, m) = (a.len(), b.len());
    let mut d = vec![vec![0usize; m + 1]; n + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=n {
        for j in 1..=m {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[n][m]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_typo_finds_its_name_and_a_stranger_none() {
        let names = ["line", "spiral", "long", "zigzag", "stopgo", "uturn", "door", "curb", "stones"];
        assert_eq!(closest_name("spirl", &names), Some("spiral"));
        assert_eq!(closest_name("Zigzga", &names), Some("zigzag"));
        assert_eq!(closest_name("stone", &names), Some("stones"));
        assert_eq!(closest_name("circle", &names), None);
        // Equally near to two: no guess.
        assert_eq!(closest_name("lone", &names), None);
    }
}
