//! Output files that are never half-written: each is checked before any
//! simulation runs (its directory exists or can be made, it is not a
//! directory, it does not exist unless overwriting was asked for, files
//! can be created beside it) and written to a temporary file in the same
//! directory, renamed into place only when complete. On any error the old
//! file, if any, is untouched and the temporary file is removed.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an output cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The path names a directory.
    #[error("`{0}` is a directory, not a file")]
    IsDirectory(PathBuf),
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
    /// Writing or renaming failed (a full disk, a file-size limit, …).
    #[error("cannot write `{path}`: {source}")]
    Write {
        /// The output.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// An output file whose path was checked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Output {
    path: PathBuf,
}

impl Output {
    /// Checks `path` as an output, making its directory if needed; an
    /// existing file is refused unless `force`.
    pub fn prepare(path: &Path, force: bool) -> Result<Self, OutputError> {
        if path.is_dir() {
            return Err(OutputError::IsDirectory(path.to_path_buf()));
        }
        if path.exists() && !force {
            return Err(OutputError::Exists(path.to_path_buf()));
        }
        let dir = directory_of(path);
        let unwritable = |source| OutputError::Directory {
            dir: dir.to_path_buf(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(unwritable)?;
        // Proves files can be created there; removed when dropped.
        tempfile::NamedTempFile::new_in(dir).map_err(unwritable)?;
        Ok(Self {
            path: path.to_path_buf(),
        })
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes the file whole: `fill` writes into a buffered temporary file
    /// beside it, which replaces the path only when `fill`, the flush and
    /// the sync succeeded. Returns what `fill` returned.
    pub fn write<T, E: Into<std::io::Error>>(
        &self,
        fill: impl FnOnce(&mut BufWriter<&mut std::fs::File>) -> Result<T, E>,
    ) -> Result<T, OutputError> {
        let failed = |source| OutputError::Write {
            path: self.path.clone(),
            source,
        };
        let mut tmp = temporary_beside(&self.path).map_err(failed)?;
        let value = {
            let mut out = BufWriter::new(tmp.as_file_mut());
            let value = fill(&mut out).map_err(|e| failed(e.into()))?;
            out.flush().map_err(failed)?;
            value
        };
        tmp.as_file().sync_all().map_err(failed)?;
        tmp.persist(&self.path).map_err(|e| failed(e.error))?;
        Ok(value)
    }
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
