"""Output files of the Python writers (``quadsmc.distributed``'s ``out=``,
``python -m quadsmc.distributed --out``), by the rules of the Rust CLI's
``--out`` (``quadsmc_sim::output``):

1. a path that is a directory (or a symlink to one) is refused;
2. an existing path is refused unless ``force``;
3. a regular file, a symlink to one or a dangling symlink is written to a
   temporary file in the directory of the symlink's resolved target and
   renamed onto that target (the symlink stays a symlink): written whole
   or not at all, the old file untouched on any error or interruption;
4. an existing path that is not a regular file, a FIFO or a character
   device such as ``/dev/null``, is opened and written in place, never
   replaced by a regular file; a block device (or a socket) is refused.

:func:`check` refuses what 1, 2 and 4 refuse, and a target directory
that cannot be made or where files cannot be created, before anything
runs (a missing directory is made, as the Rust CLI makes it);
:class:`Output` writes by 3 and 4.
"""

from __future__ import annotations

import os
import stat
import tempfile
import uuid

from .errors import InputError


def _mode(path: str) -> int | None:
    """The file type bits of what ``path`` resolves to; None when nothing
    is there (a dangling symlink included)."""
    try:
        return os.stat(path).st_mode
    except FileNotFoundError:
        return None
    except OSError as e:
        raise InputError(f"out = {path!r}: {e.strerror}") from None


def _streamed(mode: int | None) -> bool:
    """Whether a file of that type is written in place: a FIFO or a character device."""
    return mode is not None and (stat.S_ISFIFO(mode) or stat.S_ISCHR(mode))


def _target(path: str) -> str:
    """The file a rename must replace: a symlink's resolved target, else the path."""
    return os.path.realpath(path) if os.path.islink(path) else path


def check(path: str, force: bool, force_hint: str = "force=True") -> None:
    """Refuses ``path`` as an output (``InputError`` naming it) when it is
    a directory or a block device, when it exists and ``force`` is false
    (the message says to pass ``force_hint``), or, unless it is a FIFO or
    a character device, when files cannot be created in its target's
    directory."""
    mode = _mode(path)
    if mode is not None:
        if stat.S_ISDIR(mode):
            raise InputError(f"out = {path!r}: is a directory, not a file")
        if stat.S_ISBLK(mode):
            raise InputError(f"out = {path!r}: is a block device")
        if not (stat.S_ISREG(mode) or _streamed(mode)):
            raise InputError(f"out = {path!r}: is not a file, a FIFO or a character device")
        if not force:
            raise InputError(f"out = {path!r}: exists; pass {force_hint} to replace it")
        if _streamed(mode):
            return
    directory = os.path.dirname(_target(path)) or "."
    try:
        os.makedirs(directory, exist_ok=True)
    except OSError as e:
        raise InputError(f"out = {path!r}: cannot make the directory {directory!r}: {e.strerror}") from None
    try:
        with tempfile.TemporaryFile(dir=directory):
            pass
    except OSError as e:
        raise InputError(f"out = {path!r}: cannot create files in {directory!r}: {e.strerror}") from None


class Output:
    """The file object ``file`` that writes ``path`` (checked by
    :func:`check`): a temporary file beside the target, renamed onto it by
    :meth:`commit`, or, for a FIFO or a character device, the path itself
    opened for writing. ``binary`` and ``options`` are ``open``'s."""

    def __init__(self, path: str, binary: bool = False, **options):
        self.path = path
        kind = "b" if binary else ""
        if _streamed(_mode(path)):
            self.temporary = None
            self.file = open(path, "w" + kind, **options)
            return
        self.target = _target(path)
        directory, name = os.path.split(self.target)
        self.temporary = os.path.join(directory, f".{name}.{uuid.uuid4().hex[:12]}.tmp")
        self.file = open(self.temporary, "x" + kind, **options)

    def commit(self) -> None:
        """Closes the file; a temporary one, synced, replaces the target
        (removed instead if that fails)."""
        if self.temporary is None:
            self.file.close()
            return
        try:
            self.file.flush()
            os.fsync(self.file.fileno())
            self.file.close()
            os.replace(self.temporary, self.target)
        except BaseException:
            self.discard()
            raise

    def discard(self) -> None:
        """Closes the file and removes the temporary one, leaving the target as it was."""
        try:
            self.file.close()
        finally:
            if self.temporary is not None and os.path.exists(self.temporary):
                os.remove(self.temporary)
