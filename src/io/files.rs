//! Files at the boundary: bounded text reads (a size limit, no binary), short excerpts for
//! error messages, and outputs written whole — beside the target as `NAME.partial`, renamed
//! into place only when complete. [`Output::create`] (recordings) never replaces an existing
//! file or `.partial` unless the caller says so (`--force`); [`write_whole`] (figures, frames,
//! reports: derived outputs a command regenerates) replaces them.

use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest parameter, course, mapping or data file read (bytes).
pub const TEXT_FILE_LIMIT: u64 = 4 << 20;
/// Largest recording read (bytes): about 4.5 hours at the default step.
pub const RECORDING_LIMIT: u64 = 2 << 30;

/// A file that cannot be read or written as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FileError {
    /// The operating system refused.
    #[error("{path}: {what}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// What was being done.
        what: String,
        /// The system's reason.
        reason: String,
    },
    /// Larger than the reader accepts.
    #[error(
        "{path}: larger than {limit} bytes, the most rotorsim reads for {what}: is it the right file?"
    )]
    TooLarge {
        /// The file.
        path: String,
        /// What it was read as.
        what: String,
        /// The limit (bytes).
        limit: u64,
    },
    /// Not text.
    #[error(
        "{path}: not a text file (NUL byte at byte {offset}, or invalid UTF-8): {what} must be text"
    )]
    Binary {
        /// The file.
        path: String,
        /// What it was read as.
        what: String,
        /// Where the first bad byte is.
        offset: usize,
    },
    /// The output exists and may not be replaced.
    #[error("{path} exists: pass --force to replace it, or choose another path")]
    Exists {
        /// The file.
        path: String,
    },
}

fn io_error(path: &Path, what: &str, e: &std::io::Error) -> FileError {
    FileError::Io {
        path: path.display().to_string(),
        what: what.into(),
        reason: e.to_string(),
    }
}

/// Reads the text file at `path` (read as `what`, e.g. "a course file"), refusing more than
/// `limit` bytes (it reads at most `limit + 1`, so `/dev/zero` is safe) and binary data; a
/// leading UTF-8 byte-order mark is dropped.
pub fn read_text_limited(path: &Path, what: &str, limit: u64) -> Result<String, FileError> {
    read_limited(path, what, limit, false).map(|t| t.text)
}

/// A text file as [`read_text_limited_cut`] read it: the text, and how many of the file's
/// bytes before and after it were left out (so `bom + text.len()` is where the text ends in
/// the file).
#[derive(Debug, Clone, PartialEq)]
pub struct CutText {
    /// The text.
    pub text: String,
    /// Bytes of a byte-order mark before it (0 or 3).
    pub bom: usize,
    /// Bytes after it: the part of a character the end cut short, or a run of NULs.
    pub dropped_tail: usize,
}

/// [`read_text_limited`] for a file a writer may have been killed in the middle of (a
/// recording): a file that ends inside a multi-byte character reads up to the character
/// before it, as a file cut at that byte would; a file that ends in a run of NUL bytes (what
/// a power cut leaves) reads up to the first of them. [`CutText`] says how many bytes were
/// left out at either end. Invalid UTF-8 or a NUL anywhere else is still refused as binary.
pub fn read_text_limited_cut(path: &Path, what: &str, limit: u64) -> Result<CutText, FileError> {
    read_limited(path, what, limit, true)
}

fn read_limited(path: &Path, what: &str, limit: u64, cut_ok: bool) -> Result<CutText, FileError> {
    let f = std::fs::File::open(path).map_err(|e| io_error(path, "cannot open it", &e))?;
    let too_large = || FileError::TooLarge {
        path: path.display().to_string(),
        what: what.into(),
        limit,
    };
    // A regular file says its size: refuse it unread (a sparse 2 GB file costs nothing).
    if f.metadata().is_ok_and(|m| m.is_file() && m.len() > limit) {
        return Err(too_large());
    }
    let mut bytes = Vec::new();
    f.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io_error(path, "cannot read it", &e))?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    let binary = |offset| FileError::Binary {
        path: path.display().to_string(),
        what: what.into(),
        offset,
    };
    let mut nul_tail = 0;
    if let Some(i) = bytes.iter().position(|&b| b == 0) {
        // A file whose writer died with the power leaves its last blocks as zeros on ext4 and
        // XFS: a run of NULs to the end, after the data. For such a file read the text before
        // them, as a file cut there (its last line is then cut or its end marker missing,
        // which the reader reports); NULs anywhere else are binary data.
        if !(cut_ok && bytes[i..].iter().all(|&b| b == 0)) {
            return Err(binary(i));
        }
        nul_tail = bytes.len() - i;
        bytes.truncate(i);
    }
    // A byte-order mark (a spreadsheet or an editor saving "UTF-8 with BOM") is not text.
    let bom = if bytes.starts_with(&[0xEF, 0xBB, 0xBF]) {
        bytes.drain(..3);
        3
    } else {
        0
    };
    let read = |text: String, cut: usize| CutText {
        text,
        bom,
        dropped_tail: cut + nul_tail,
    };
    let binary = |offset: usize| binary(offset + bom);
    match String::from_utf8(bytes) {
        Ok(text) => Ok(read(text, 0)),
        // `error_len` is `None` only for a sequence the end of the input cut short.
        Err(e) if cut_ok && e.utf8_error().error_len().is_none() => {
            let valid = e.utf8_error().valid_up_to();
            let mut bytes = e.into_bytes();
            let cut = bytes.len() - valid;
            bytes.truncate(valid);
            let text =
                String::from_utf8(bytes).map_err(|e| binary(e.utf8_error().valid_up_to()))?;
            Ok(read(text, cut))
        }
        Err(e) => Err(binary(e.utf8_error().valid_up_to())),
    }
}

/// At most `max_chars` characters of `text` for an error message, control characters
/// shown as `?`, with `…` when cut.
pub fn excerpt(text: &str, max_chars: usize) -> String {
    let mut out: String = text
        .chars()
        .take(max_chars)
        .map(|c| if c.is_control() && c != '\n' { '?' } else { c })
        .collect();
    if text.chars().nth(max_chars).is_some() {
        out.push('…');
    }
    out
}

/// An output being written: the bytes go to `NAME.partial` beside the target, which
/// [`Output::commit`] renames into place. A run that dies leaves the target as it was and
/// its data in the `.partial` file.
#[derive(Debug)]
pub struct Output {
    target: PathBuf,
    partial: PathBuf,
    /// The target is not a regular file (`/dev/null`, a FIFO, a terminal): written in place,
    /// never renamed over or removed — a rename would replace the device with a file.
    direct: bool,
    /// A second handle on the partial file: it keeps the writer's lock (locks belong to the
    /// open file, which both handles share) until the rename, after the writer has closed its
    /// own handle.
    _lock: Option<std::fs::File>,
}

impl Output {
    /// Reserves `target`: refuses an existing one unless `force`, and creates the partial file
    /// (so an unwritable directory fails now, before any work). Returns the open file.
    pub fn create(target: &Path, force: bool) -> Result<(Self, std::fs::File), FileError> {
        if target.is_dir() {
            return Err(FileError::Io {
                path: target.display().to_string(),
                what: "cannot write it".into(),
                reason: "it is a directory; give a file name".into(),
            });
        }
        if let Ok(meta) = std::fs::metadata(target)
            && !meta.is_file()
        {
            // A device or a pipe holds no earlier data to protect: write to it as it is.
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(target)
                .map_err(|e| io_error(target, "cannot write to it", &e))?;
            return Ok((
                Self {
                    target: target.to_path_buf(),
                    partial: target.to_path_buf(),
                    direct: true,
                    _lock: None,
                },
                file,
            ));
        }
        if target.exists() && !force {
            return Err(FileError::Exists {
                path: target.display().to_string(),
            });
        }
        let partial = partial_path(target);
        // Never over an earlier `.partial` (a crashed run's data, or a run writing now)
        // unless forced.
        let mut open = std::fs::OpenOptions::new();
        open.write(true);
        if force {
            // Not truncated on open: first the lock, so that a --force never empties a
            // `.partial` another run is writing now.
            open.create(true);
        } else {
            open.create_new(true);
        }
        let file = open.open(&partial).map_err(|e| {
            if e.kind() == std::io::ErrorKind::AlreadyExists {
                FileError::Io {
                    path: partial.display().to_string(),
                    what: "exists".into(),
                    reason: "it holds an unfinished run's data (or one is writing it now): move it away, or pass --force".into(),
                }
            } else {
                io_error(
                    &partial,
                    "cannot create it (check the directory exists and is writable)",
                    &e,
                )
            }
        })?;
        // The writer holds an exclusive advisory lock on its file from here until it is
        // renamed into place: another run forced onto the same name, or a rating
        // (`record::append_rating`), waits for no one and is refused instead.
        let busy = || FileError::Io {
            path: partial.display().to_string(),
            what: "is being written".into(),
            reason:
                "another rotorsim is recording into it now: let it finish, or choose another name"
                    .into(),
        };
        if !lock_exclusive(&file) || !still_named(&file, &partial) {
            // Not emptied: it is another run's (or that run has just renamed it into place).
            return Err(busy());
        }
        file.set_len(0)
            .map_err(|e| io_error(&partial, "cannot empty it", &e))?;
        let lock = file
            .try_clone()
            .map_err(|e| io_error(&partial, "cannot open a second handle on it", &e))?;
        Ok((
            Self {
                target: target.to_path_buf(),
                partial,
                direct: false,
                _lock: Some(lock),
            },
            file,
        ))
    }

    /// What [`Output::create`] would refuse, checked now without keeping a file: the target
    /// exists (without `force`), is a directory, or cannot be written beside.
    pub fn check(target: &Path, force: bool) -> Result<(), FileError> {
        // A device or a pipe is written in place and holds nothing to protect; opening a
        // pipe to check it would block, or hand its reader an empty stream.
        if let Ok(meta) = std::fs::metadata(target)
            && !meta.is_file()
            && !meta.is_dir()
        {
            return Ok(());
        }
        Self::create(target, force).map(|(out, _)| out.discard())
    }

    /// The file being written.
    pub fn partial(&self) -> &Path {
        &self.partial
    }

    /// The target.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Renames the finished file into place.
    pub fn commit(self) -> Result<PathBuf, FileError> {
        if self.direct {
            return Ok(self.target);
        }
        std::fs::rename(&self.partial, &self.target).map_err(|e| {
            io_error(
                &self.partial,
                &format!(
                    "cannot rename it to {} (the data is kept in it)",
                    self.target.display()
                ),
                &e,
            )
        })?;
        Ok(self.target)
    }

    /// Removes the partial file (nothing worth keeping was written).
    pub fn discard(self) {
        if !self.direct {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

/// Where [`Output::create`] writes `target` until it is renamed into place: `NAME.partial`
/// beside it.
pub fn partial_path(target: &Path) -> PathBuf {
    let mut name = target.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    target.with_file_name(name)
}

/// Takes an exclusive advisory lock on `file` without waiting: `false` when another open
/// file holds one (a writer at work). A file system without locks counts as unlocked, so a
/// recording on it still works (unguarded, as before locks).
pub fn lock_exclusive(file: &std::fs::File) -> bool {
    match file.try_lock() {
        Ok(()) | Err(std::fs::TryLockError::Error(_)) => true,
        Err(std::fs::TryLockError::WouldBlock) => false,
    }
}

/// Whether `path` still names the file `file` was opened as (Unix: the same device and
/// inode). Between opening a `.partial` and locking it, its writer may have renamed it into
/// place and let go of its lock: the lock then holds another name's file.
fn still_named(file: &std::fs::File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), std::fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

/// Writes `bytes` to `path` whole or not at all (through a `.partial` file), replacing it.
pub fn write_whole(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    use std::io::Write;
    let (out, mut f) = Output::create(path, true)?;
    // Whole against a killed process (not a power cut: no fsync, frames are written by the
    // thousand).
    if let Err(e) = f.write_all(bytes) {
        let err = io_error(out.partial(), "cannot write it", &e);
        out.discard();
        return Err(err);
    }
    out.commit().map(|_| ())
}

/// Creates the output folder `dir` (and its parents). A file where the folder (or one of its
/// parents) should be is named as such: the OS says only "File exists" or "Not a directory".
pub fn create_output_dir(dir: &Path) -> Result<(), FileError> {
    // A file, a device or a pipe where a folder should be (`--plot /dev/null`).
    if let Some(file) = dir
        .ancestors()
        .find(|a| !a.as_os_str().is_empty() && a.exists() && !a.is_dir())
    {
        return Err(FileError::Io {
            path: dir.display().to_string(),
            what: "cannot be created as the output folder".into(),
            reason: format!(
                "{} is a file, not a folder: choose another output folder",
                file.display()
            ),
        });
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| io_error(dir, "cannot create it as the output folder", &e))
}

/// Refuses a run whose input recording `input` is one of the files it would write
/// (`outputs`; `what` names the command): the report would replace the data it was made from.
pub fn refuse_output_over_input(
    input: &Path,
    outputs: impl IntoIterator<Item = PathBuf>,
    what: &str,
) -> Result<(), FileError> {
    let Ok(canon) = input.canonicalize() else {
        return Ok(());
    };
    match outputs
        .into_iter()
        .find(|o| o.canonicalize().ok().as_ref() == Some(&canon))
    {
        Some(o) => Err(FileError::Io {
            path: input.display().to_string(),
            what: format!("is the recording and {what}'s output {}", o.display()),
            reason: "choose another output folder".into(),
        }),
        None => Ok(()),
    }
}

/// Makes `dir` ready for a new numbered frame sequence (`frame_00000.png`, …): creates it,
/// and refuses if it holds frames of an earlier run, unless `force`, which deletes them first
/// (so no stale frame is left after the new ones). Returns how many were deleted.
pub fn prepare_frame_dir(dir: &Path, force: bool) -> Result<usize, FileError> {
    create_output_dir(dir)?;
    let old: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| io_error(dir, "cannot list it", &e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("frame_") && n.ends_with(".png"))
        })
        .collect();
    if old.is_empty() {
        return Ok(0);
    }
    if !force {
        return Err(FileError::Io {
            path: dir.display().to_string(),
            what: format!("holds {} frames (frame_*.png) of an earlier run", old.len()),
            reason: "pass --force to delete them first, or choose another --out".into(),
        });
    }
    for p in &old {
        std::fs::remove_file(p).map_err(|e| io_error(p, "cannot delete the old frame", &e))?;
    }
    Ok(old.len())
}
