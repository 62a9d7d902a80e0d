"""Writing files atomically: a reader sees the old file or the new one, never half of one."""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

# The temporary files of `atomic_output`: `.<name>.<mkstemp's 8 characters>.tmp`.
TEMPORARY = re.compile(r"\..+\.[A-Za-z0-9_]{8}\.tmp")


class OutputError(OSError):
    """An output that cannot be written; the message is one line naming the path and why."""


def describe_os_error(error: OSError) -> str:
    """An OSError's reason in words (`No space left on device`), without its paths."""
    return error.strerror or str(error)


def check_writable(path: str | Path, *, folder: bool = False) -> Path:
    """Refuse, before anything is written, an output that cannot be made at `path` (a file,
    or a folder if `folder`): OutputError, naming the path, if it exists as the other kind,
    would lie under a file, or under a folder this process may not write."""
    target = Path(path)
    wanted, other = ("folder", "file") if folder else ("file", "folder")
    if target.exists() and target.is_dir() != folder:
        raise OutputError(f"{target}: is a {other}, not a {wanted}")
    below = next(parent for parent in target.absolute().parents if parent.exists())
    if not below.is_dir():
        raise OutputError(f"{target}: cannot be created, {below} is a file")
    if not os.access(below, os.W_OK | os.X_OK):
        raise OutputError(f"{target}: cannot be written, {below} is not writable")
    return target


def prepare_folder(path: str | Path) -> Path:
    """Create the folder `path` (and its parents) unless it exists; OutputError, naming the
    path, if it is a file, lies under a file, or cannot be created."""
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        below = next((parent for parent in folder.parents if parent.exists()), None)
        if below is not None and not below.is_dir():
            raise OutputError(f"{folder}: cannot create the folder, {below} is a file") from None
        raise OutputError(f"{folder}: cannot create the folder ({describe_os_error(error)})") from None
    return folder


@contextmanager
def atomic_output(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside `path`; when the block succeeds, it replaces `path`.

    If the block raises, the temporary file is removed and `path` is left as it was. The
    parent folder is created if missing. An OSError while creating, writing or replacing
    the file (a full disk, a folder that cannot be written) becomes an OutputError naming
    `path`.
    """
    target = Path(path)
    if target.is_dir():
        raise OutputError(f"{target}: is a folder, not a file")
    try:
        prepare_folder(target.parent)
    except OutputError as error:
        raise OutputError(f"{target}: cannot create the folder for it ({error})") from None
    try:
        handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({describe_os_error(error)})") from None
    os.close(handle)
    try:
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes 0600; give what open() would
        yield Path(temporary)
        with open(temporary, "rb+") as written:
            os.fsync(written.fileno())
        os.replace(temporary, target)
    except OutputError:
        raise
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({describe_os_error(error)})") from None
    finally:
        if os.path.exists(temporary):
            os.unlink(temporary)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write `text` (UTF-8) to `path` atomically."""
    with atomic_output(path) as temporary:
        temporary.write_text(text, encoding="utf-8")


def is_temporary(path: Path) -> bool:
    """Whether `path` is a temporary file of `atomic_output` (left behind if its writer was killed)."""
    return path.is_file() and TEMPORARY.fullmatch(path.name) is not None


def remove_temporaries(folder: Path) -> None:
    """Remove the temporary files a killed writer left in `folder` (one that holds a single
    writer's outputs, such as a run directory), so that they do not pile up."""
    if folder.is_dir():
        for path in folder.iterdir():
            if is_temporary(path):
                path.unlink(missing_ok=True)
