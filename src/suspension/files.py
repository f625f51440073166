"""Writing files safely: the package's one atomic writer, appends, output checks and run locks.

Every file the package writes goes through :func:`write_atomically` (or :func:`append` for a
record that grows). The rules, the same for every command:

* A **symlink** is followed: its target is written, atomically, through a temporary file in the
  *target's* folder (``os.replace`` only renames within one file system). The link stays a link.
* An existing **non-regular file** (a FIFO, a device such as ``/dev/full``, a folder) is refused
  with a ``ValueError`` before anything is written (:func:`check_output`).
* New files get the mode the **umask** gives (``0o666 & ~umask``), like any program's output; a
  file that exists keeps its mode.
* A temporary file is named ``.NAME.PID.suspension-tmp`` (a name no other program uses). One
  left behind by a killed run of this package (its process no longer exists) is removed the next
  time a file of that folder is written (:func:`remove_stale_temporaries`); nothing else is.
* A name is refused before any work when it, its temporary file or its lock file would be longer
  than the file system allows (:func:`check_output`).
* :class:`RunLock` holds an exclusive lock for a run's lifetime, so that a second run on the same
  output fails at once with a message naming the first. The lock file is opened without
  following links: a lock path that is a symlink or has other hard links is refused, never
  written through.
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import re
import stat
import time
from pathlib import Path

TEMPORARY_SUFFIX = ".suspension-tmp"
_TEMPORARY = re.compile(r"^\..+\.(\d+)\.suspension-tmp$")
_PID_DIGITS = 10  # the longest process id a temporary name holds (2**32 has 10 digits)


def temporary_name(name: str, pid: int | None = None) -> str:
    """The name of the temporary file that :func:`write_atomically` writes ``name`` through."""
    return f".{name}.{os.getpid() if pid is None else pid}{TEMPORARY_SUFFIX}"


def lock_name(name: str) -> str:
    """The name of the lock file beside the output ``name`` (see :class:`RunLock`)."""
    return f".{name}.lock"


def _name_limit(folder: Path) -> int:
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        return 255


def resolve(path: Path | str) -> Path:
    """The file that writing ``path`` really changes: symlinks followed, made absolute."""
    return Path(os.path.realpath(Path(path).expanduser()))


def check_output(path: Path | str, name: str = "output") -> Path:
    """Check that ``path`` can be written as a regular file; return the file it resolves to.

    Refused (``ValueError`` naming ``name`` and the path): an existing FIFO, device, socket or
    folder; a folder that cannot be created or written; an existing file that cannot be written.
    Nothing is created or changed.
    """
    target = resolve(path)
    shown = f"{name} {str(path)!r}"
    if not target.name or target == Path(target.anchor):
        raise ValueError(f"{shown} has no file name; give a file name such as results.txt")
    try:  # what the path itself opens (/dev/stdout resolves to a pipe with no real path)
        opened = os.stat(Path(path).expanduser())
    except OSError:
        opened = None
    if opened is not None and not stat.S_ISREG(opened.st_mode):
        if stat.S_ISDIR(opened.st_mode):
            raise ValueError(f"{shown} is a folder; give a file name")
        raise ValueError(
            f"{shown} is not a regular file (a FIFO, pipe, device or socket); write to a "
            "regular file"
        )
    if target.exists() or target.is_symlink():
        mode = target.stat().st_mode if target.exists() else 0
        if stat.S_ISDIR(mode):
            raise ValueError(f"{shown} is a folder; give a file name")
        if not stat.S_ISREG(mode):
            raise ValueError(
                f"{shown} is not a regular file (a FIFO, device or socket); write to a regular file"
            )
        if not os.access(target, os.W_OK):
            raise ValueError(f"{shown} is not writable")
    folder = target.parent
    while not folder.exists():  # the folder will be created: its nearest existing ancestor
        folder = folder.parent
    if not folder.is_dir():
        raise ValueError(f"{shown}: {str(folder)!r} is not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"{shown}: the folder {str(folder)!r} is not writable")
    longest = max(
        len(n.encode("utf-8"))
        for n in (temporary_name(target.name, 10**_PID_DIGITS - 1), lock_name(target.name))
    )
    if longest > _name_limit(folder):
        allowed = _name_limit(folder) - (longest - len(target.name.encode("utf-8")))
        raise ValueError(
            f"{shown}: the file name is {len(target.name.encode('utf-8'))} bytes long; with its "
            f"temporary and lock files it must be at most {allowed} bytes here"
        )
    return target


def check_distinct(paths: dict[str, Path | str]) -> None:
    """``ValueError`` if two of the named output paths are the same file (after symlinks)."""
    seen: dict[Path, str] = {}
    for name, path in paths.items():
        target = resolve(path)
        if target in seen:
            raise ValueError(
                f"{seen[target]} and {name} are the same file {str(target)!r}; "
                "give them different names"
            )
        seen[target] = name


def _process_exists(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_temporaries(folder: Path | str) -> list[Path]:
    """Remove this package's temporary files (``.NAME.PID.suspension-tmp``, regular files
    only) whose process no longer exists.

    Returns the removed paths. Temporary files of running processes, and every other file
    (``.notes.2024.tmp`` of another program, say), are left alone.
    """
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        match = _TEMPORARY.match(entry.name)
        if (
            match
            and entry.is_file(follow_symlinks=False)
            and int(match.group(1)) != os.getpid()
            and not _process_exists(int(match.group(1)))
        ):
            try:
                os.unlink(entry.path)
                removed.append(Path(entry.path))
            except FileNotFoundError:
                pass
    return removed


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _fsync_folder(folder: Path) -> None:
    descriptor = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


_CLEANED: set[Path] = set()  # folders this process has already cleaned


def write_atomically(
    path: Path | str,
    data: str | bytes,
    *,
    name: str = "output",
    sync_folder: bool = True,
    exclusive: bool = False,
) -> Path:
    """Write ``data`` to ``path`` so that a reader sees the old file or the new one, never half.

    The text (UTF-8) or bytes go to a temporary file in the folder of the file ``path``
    resolves to (a symlink's target is written, the link kept), are flushed to disk, and the
    temporary file is renamed over the target. A new file gets the umask's mode, an existing
    one keeps its mode. Refuses a FIFO, device or folder (see :func:`check_output`) before
    writing. Stale temporary files of killed runs in that folder are removed first (once per
    process and folder). With ``sync_folder`` the folder is flushed too, so that the rename
    itself survives a power cut (a file rewritten often, such as a checkpoint, may skip it: an
    older version then survives instead). With ``exclusive`` the finished temporary file is
    hard-linked to the target instead, which fails if the target exists by then: a file that
    another process created after the caller checked is never replaced (``FileExistsError``).

    Returns
    -------
    Path
        The file written (symlinks resolved).
    """
    target = check_output(path, name)
    folder = target.parent
    folder.mkdir(parents=True, exist_ok=True)
    if folder not in _CLEANED:
        remove_stale_temporaries(folder)
        _CLEANED.add(folder)
    mode = (target.stat().st_mode & 0o7777) if target.exists() else 0o666 & ~_umask()
    temporary = folder / temporary_name(target.name)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        descriptor = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(descriptor, "wb") as stream:
            stream.write(payload)
            stream.flush()
            os.fchmod(stream.fileno(), mode)
            os.fsync(stream.fileno())
        if exclusive:
            os.link(temporary, target)  # atomic, and never over an existing file
            temporary.unlink()
        else:
            os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    if sync_folder:
        _fsync_folder(folder)
    return target


def append(path: Path | str, text: str, *, sync: bool = True) -> None:
    """Append ``text`` (UTF-8) to ``path`` and flush it to disk (``fsync``) when ``sync``.

    The cost does not depend on the size of the file. The file must exist (create it with
    :func:`write_atomically`).
    """
    with open(path, "ab") as stream:
        stream.write(text.encode("utf-8"))
        stream.flush()
        if sync:
            os.fsync(stream.fileno())


def truncate(path: Path | str, size: int) -> None:
    """Cut ``path`` to its first ``size`` bytes and flush it to disk."""
    with open(path, "r+b") as stream:
        stream.truncate(size)
        stream.flush()
        os.fsync(stream.fileno())


class RunLock:
    """An exclusive lock held for a run's lifetime (``with RunLock(path, owner): ...``).

    The lock is an advisory ``flock`` on the file ``path`` (created with the umask's mode),
    which records who holds it (``owner``, the process id and the start time). A second
    :class:`RunLock` on the same file, from any process, fails at once with a ``ValueError``
    that names the holder. The lock ends with the ``with`` block or the process (even a killed
    one: the kernel releases it), and the file is removed when the block ends.
    """

    def __init__(self, path: Path | str, owner: str = "") -> None:
        self.path = Path(path)
        self.owner = owner
        self._descriptor: int | None = None

    def __enter__(self) -> RunLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        while True:
            descriptor = self._open()
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as error:
                os.close(descriptor)
                if error.errno not in (errno.EWOULDBLOCK, errno.EACCES):
                    raise
                raise ValueError(
                    f"another run is writing these files: {self.holder()}; "
                    f"wait for it to finish (lock {str(self.path)!r})"
                ) from None
            try:  # the holder may have removed the file between our open and our lock
                same = os.fstat(descriptor).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(descriptor)
        record = {
            "pid": os.getpid(),
            "started": time.strftime("%Y-%m-%d %H:%M:%S"),
            "owner": self.owner,
        }
        os.ftruncate(descriptor, 0)
        os.pwrite(descriptor, (json.dumps(record) + "\n").encode("utf-8"), 0)
        self._descriptor = descriptor
        return self

    def _open(self) -> int:
        """Open the lock file without following a link; refuse one with other hard links."""
        shown = f"the lock file {str(self.path)!r}"
        try:
            descriptor = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o666)
        except OSError as error:
            if error.errno == errno.ELOOP:
                raise ValueError(
                    f"{shown} is a symbolic link; a lock is never written through a link: "
                    "remove the link"
                ) from None
            raise
        status = os.fstat(descriptor)
        if not stat.S_ISREG(status.st_mode) or status.st_nlink != 1:
            os.close(descriptor)
            what = (
                "is not a regular file"
                if not stat.S_ISREG(status.st_mode)
                else (f"has {status.st_nlink - 1} other hard link(s)")
            )
            raise ValueError(
                f"{shown} {what}; a lock is never written into another file: remove it"
            )
        return descriptor

    def holder(self) -> str:
        """Who holds the lock, as written in the lock file (or ``"unknown"``)."""
        try:
            record = json.loads(self.path.read_text(encoding="utf-8"))
            return f"process {record['pid']} ({record['owner']}, started {record['started']})"
        except (OSError, ValueError, KeyError, TypeError):
            return "unknown"

    def __exit__(self, *exception) -> None:
        if self._descriptor is not None:
            self.path.unlink(missing_ok=True)
            os.close(self._descriptor)  # releases the flock
            self._descriptor = None


class RecordLock:
    """An exclusive lock on a run's record file itself (``with RecordLock(path): ...``).

    Unlike :class:`RunLock`, whose lock file a user can delete, this ``flock`` sits on the
    record's own inode, so a live run is found as long as its record exists. A second holder
    fails at once with a ``ValueError``. A missing file is not locked (nothing to protect).
    """

    def __init__(self, path: Path | str, name: str = "output") -> None:
        self.path = Path(path)
        self.name = name
        self._descriptor: int | None = None

    def __enter__(self) -> RecordLock:
        try:
            descriptor = os.open(self.path, os.O_RDONLY)
        except FileNotFoundError:
            return self
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            os.close(descriptor)
            if error.errno not in (errno.EWOULDBLOCK, errno.EACCES):
                raise
            raise ValueError(
                f"another run is writing {self.name} {str(self.path)!r} (its record is locked); "
                "wait for it to finish"
            ) from None
        self._descriptor = descriptor
        return self

    def __exit__(self, *exception) -> None:
        if self._descriptor is not None:
            os.close(self._descriptor)
            self._descriptor = None
