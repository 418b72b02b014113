//! Output files that are never half-written, and special files that are
//! never replaced. Each output is checked before any simulation runs:
//!
//! - a symlink is followed (through every link of a chain) to the path it
//!   names, which is the output from then on: the link stays a link;
//! - a directory is refused, and so are a block device and a socket;
//! - an existing path is refused unless overwriting was asked for
//!   (`--force`);
//! - a path that does not exist, or a regular file, is written to a
//!   temporary file in the same directory (made if need be), renamed into
//!   place only when complete: on any error the old file, if any, is
//!   untouched and the temporary file is removed;
//! - a FIFO or a character device (`/dev/null`, `/dev/stdout`, a pipe a
//!   reader waits on) is written in place, as a stream, never replaced by
//!   a regular file.
//!
//! A command that writes several files stages them all ([`Output::stage`])
//! and commits them ([`Staged::commit`]) only once every one is complete,
//! so that a failure leaves none of them (the rename of each is atomic;
//! only a failure between two renames, which needs the directory to
//! change under the command, could leave some).

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an output cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The path names a directory.
    #[error("`{0}` is a directory, not a file")]
    IsDirectory(PathBuf),
    /// The path names a block device, a socket or another kind of file
    /// that is not written.
    #[error("`{0}` is {1}: not written")]
    NotWritable(PathBuf, &'static str),
    /// The file exists and overwriting was not asked for.
    #[error("`{0}` exists: pass --force to overwrite it")]
    Exists(PathBuf),
    /// Its directory cannot be made, or files cannot be created in it.
    #[error("cannot write in `{dir}`: {source}")]
    Directory {
        /// The directory.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A symlink that cannot be followed (a loop, or an unreadable link).
    #[error("cannot follow the symlink `{path}`: {source}")]
    Link {
        /// The link.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Writing or renaming failed (a full disk, a file-size limit, …).
    #[error("cannot write `{path}`: {source}")]
    Write {
        /// The output.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// How an output is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// Through a temporary file renamed onto the path.
    Replaced,
    /// In place, as a stream (a FIFO, a character device).
    InPlace,
}

/// An output file whose path was checked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Output {
    /// The path as given, for messages.
    path: PathBuf,
    /// The path written: `path` with its symlinks followed.
    target: PathBuf,
    kind: Kind,
}

/// The most links a chain may have (Linux's own limit).
const MAX_LINKS: usize = 40;

impl Output {
    /// Checks `path` as an output (see the module documentation), making
    /// its directory if needed; an existing file is refused unless `force`.
    pub fn prepare(path: &Path, force: bool) -> Result<Self, OutputError> {
        let target = followed(path)?;
        let kind = match std::fs::metadata(&target) {
            Err(_) => Kind::Replaced,
            Ok(meta) => {
                if meta.is_dir() {
                    return Err(OutputError::IsDirectory(path.to_path_buf()));
                }
                let kind = kind_of(&meta)
                    .map_err(|what| OutputError::NotWritable(path.to_path_buf(), what))?;
                if !force {
                    return Err(OutputError::Exists(path.to_path_buf()));
                }
                kind
            }
        };
        if kind == Kind::Replaced {
            let dir = directory_of(&target);
            let unwritable = |source| OutputError::Directory {
                dir: dir.to_path_buf(),
                source,
            };
            std::fs::create_dir_all(dir).map_err(unwritable)?;
            // Proves files can be created there; removed when dropped.
            tempfile::NamedTempFile::new_in(dir).map_err(unwritable)?;
        }
        Ok(Self {
            path: path.to_path_buf(),
            target,
            kind,
        })
    }

    /// The path as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes the file whole: `fill` writes into a buffered temporary file
    /// beside it, which replaces the path only when `fill`, the flush and
    /// the sync succeeded (a FIFO or a device: straight into it). Returns
    /// what `fill` returned.
    pub fn write<T, E: Into<std::io::Error>>(
        &self,
        fill: impl FnOnce(&mut BufWriter<&mut File>) -> Result<T, E>,
    ) -> Result<T, OutputError> {
        let (value, staged) = self.stage(fill)?;
        staged.commit()?;
        Ok(value)
    }

    /// Writes the file as [`Output::write`] does but does not put it in
    /// place yet: the [`Staged`] file replaces the path when committed,
    /// and is removed when dropped without it. (A FIFO or a device is
    /// written now: a stream cannot be held back.)
    pub fn stage<T, E: Into<std::io::Error>>(
        &self,
        fill: impl FnOnce(&mut BufWriter<&mut File>) -> Result<T, E>,
    ) -> Result<(T, Staged), OutputError> {
        let failed = |source| OutputError::Write {
            path: self.path.clone(),
            source,
        };
        let fill_and_flush = |file: &mut File| {
            let mut out = BufWriter::new(file);
            let value = fill(&mut out).map_err(|e| failed(e.into()))?;
            out.flush().map_err(failed)?;
            Ok::<T, OutputError>(value)
        };
        match self.kind {
            Kind::InPlace => {
                let mut file = OpenOptions::new()
                    .write(true)
                    .open(&self.target)
                    .map_err(failed)?;
                let value = fill_and_flush(&mut file)?;
                Ok((value, Staged(None)))
            }
            Kind::Replaced => {
                let mut tmp = temporary_beside(&self.target).map_err(failed)?;
                let value = fill_and_flush(tmp.as_file_mut())?;
                tmp.as_file().sync_all().map_err(failed)?;
                let pending = Pending {
                    tmp,
                    path: self.path.clone(),
                    target: self.target.clone(),
                };
                Ok((value, Staged(Some(pending))))
            }
        }
    }
}

/// A file written whole, not yet in place ([`Output::stage`]).
#[derive(Debug)]
pub struct Staged(Option<Pending>);

#[derive(Debug)]
struct Pending {
    tmp: tempfile::NamedTempFile,
    path: PathBuf,
    target: PathBuf,
}

impl Staged {
    /// Renames the file into place.
    pub fn commit(self) -> Result<(), OutputError> {
        match self.0 {
            None => Ok(()),
            Some(p) => p
                .tmp
                .persist(&p.target)
                .map(drop)
                .map_err(|e| OutputError::Write {
                    path: p.path,
                    source: e.error,
                }),
        }
    }
}

/// `path` with every symlink of it followed to the path it names (which
/// may not exist yet).
fn followed(path: &Path) -> Result<PathBuf, OutputError> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&current).map_err(|source| OutputError::Link {
                    path: path.to_path_buf(),
                    source,
                })?;
                current = directory_of(&current).join(link);
            }
            _ => return Ok(current),
        }
    }
    Err(OutputError::Link {
        path: path.to_path_buf(),
        source: std::io::Error::other(format!("more than {MAX_LINKS} links")),
    })
}

/// How an existing file that is not a directory is written, or what it is
/// when it is not.
fn kind_of(meta: &std::fs::Metadata) -> Result<Kind, &'static str> {
    let kind = meta.file_type();
    if kind.is_file() {
        return Ok(Kind::Replaced);
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() || kind.is_char_device() {
            return Ok(Kind::InPlace);
        }
        if kind.is_block_device() {
            return Err("a block device");
        }
        if kind.is_socket() {
            return Err("a socket");
        }
    }
    Err("not a regular file")
}

/// A temporary file in `path`'s directory, created as any new file is
/// (mode 0666 less the umask on Unix: `tempfile`'s own 0600 would make
/// every output private once renamed into place).
fn temporary_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let mut builder = tempfile::Builder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder.tempfile_in(directory_of(path))
}

/// The directory a file goes in (`.` for a bare file name).
fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    }
}
