"""One reader for every file a user gives a command: programs, sheep programs, scenarios
(and the bases they extend), and the metadata inside a policy archive.

Each kind of input has one limit on its size. A file is read only if it is a regular file,
and then at most its limit and one byte, so that `/dev/zero`, a pipe with nobody writing
to it, or a huge file is refused without being read whole (or waited on). What is read must
be UTF-8 text without NUL characters. Every refusal is an `InputError`: one line, `where:
reason`, which the reader's caller turns into its own kind of error.
"""

from __future__ import annotations

import os
import stat
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO


class InputError(ValueError):
    """An input file that cannot be read as its kind; one line naming the file and the reason."""


@dataclass(frozen=True)
class InputKind:
    """A kind of input file: what it is called in messages, and the most bytes it may hold."""

    name: str
    limit: int


#: A program (`--controller`, `--sheep`, `coevolution.dog`): an evolved program of a
#: million nodes (gp.max_size's bound) is about 10 MB of text.
PROGRAM = InputKind("program", 16 << 20)
#: A scenario file, or a base it extends.
SCENARIO = InputKind("scenario", 1 << 20)
#: The metadata member of a learned policy's archive (`shepherd.json`).
POLICY_METADATA = InputKind("policy metadata", 1 << 20)


def open_regular(path: str | Path, name: str, where: str | None = None) -> BinaryIO:
    """The file at `path` open for reading bytes; InputError naming `where` (default: the
    path) and `name`, what the file should be, if it cannot be opened or is not a regular file."""
    where = str(path) if where is None else where
    try:
        # Non-blocking, so that opening a pipe nobody writes to does not wait for a writer.
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as error:
        raise InputError(f"{where}: cannot read {name} ({error.strerror})") from None
    mode = os.fstat(descriptor).st_mode
    if not stat.S_ISREG(mode):
        os.close(descriptor)
        what = "a folder, not a file" if stat.S_ISDIR(mode) else "not a regular file: a device, pipe or socket"
        raise InputError(f"{where}: cannot read {name} ({what})")
    return os.fdopen(descriptor, "rb")


def read_text(path: str | Path, kind: InputKind, where: str | None = None) -> str:
    """The text of the file at `path`, a `kind` of input; InputError naming `where`
    (default: the path) if it is not a regular file, cannot be opened, holds more than
    `kind.limit` bytes, or is not text."""
    where = str(path) if where is None else where
    with open_regular(path, kind.name, where) as handle:
        try:
            data = handle.read(kind.limit + 1)
        except OSError as error:
            raise InputError(f"{where}: cannot read {kind.name} ({error.strerror})") from None
    return decoded(data, kind, where)


def read_member(archive: zipfile.ZipFile, member: str, kind: InputKind, where: str) -> str:
    """The text of `member` of an open zip archive, a `kind` of input; InputError naming
    `where` if it is missing, larger than `kind.limit` bytes (by its header or by what it
    inflates to), or not text."""
    try:
        info = archive.getinfo(member)
    except KeyError:
        raise InputError(f"{where}: has no {member} ({kind.name})") from None
    if info.file_size > kind.limit:  # refused by its header, before it is inflated
        raise _too_large(f"{where}: {member}", kind)
    try:
        with archive.open(info) as handle:
            data = handle.read(kind.limit + 1)
    except (OSError, zipfile.BadZipFile, EOFError, ValueError) as error:  # a corrupt member
        raise InputError(f"{where}: cannot read {member} ({kind.name}): {error}") from None
    return decoded(data, kind, f"{where}: {member}")


def decoded(data: bytes, kind: InputKind, where: str) -> str:
    """`data` (read up to `kind.limit` + 1 bytes) as text; InputError naming `where` if it
    is longer than the limit, not UTF-8, or holds a NUL character (binary)."""
    if len(data) > kind.limit:
        raise _too_large(where, kind)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError(f"{where}: not UTF-8 text (byte {error.start})") from None
    nul = text.find("\0")
    if nul >= 0:
        raise InputError(f"{where}: not text (a NUL character at character {nul})")
    return text


def _too_large(where: str, kind: InputKind) -> InputError:
    return InputError(f"{where}: larger than {kind.limit:,} bytes, the limit of a {kind.name} file")
