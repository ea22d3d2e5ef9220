"""Reading a robot file's bytes and text, for every format: a size limit checked before
reading, no devices or pipes, UTF-8 with messages that say where the bad byte is."""

from __future__ import annotations

import stat
from pathlib import Path

from ..errors import RobotFileError

__all__ = ["MAX_FILE_BYTES", "decode_text", "read_limited"]

#: Largest robot file read [bytes] (TOML, URDF, OPW yaml): a larger one, or one that is
#: no regular file (``/dev/zero``, a pipe), is refused before it is read.
MAX_FILE_BYTES = 16 * 2**20


def read_limited(p: Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of robot file ``p``; :class:`RobotFileError` if it is missing, no regular
    file, or larger than ``limit`` bytes (checked before it is read, and while reading)."""
    try:
        st = p.stat()
    except FileNotFoundError:
        raise RobotFileError(p, None, "no such file") from None
    except (OSError, ValueError) as exc:
        raise RobotFileError(p, None, f"cannot read: {getattr(exc, 'strerror', None) or exc}"
                             ) from None
    if stat.S_ISDIR(st.st_mode):
        raise RobotFileError(p, None, "cannot read: is a folder, not a robot file")
    if not stat.S_ISREG(st.st_mode):
        raise RobotFileError(p, None, "is not a regular file (a device or a pipe?); robot "
                             "files are text files")
    too_big = (f"is larger than {limit // 2**20} MiB, the limit of a robot file; is it one?")
    if st.st_size > limit:
        raise RobotFileError(p, None, too_big)
    try:
        with open(p, "rb") as f:
            raw = f.read(limit + 1)
    except OSError as exc:
        raise RobotFileError(p, None, f"cannot read: {exc.strerror or exc}") from None
    if len(raw) > limit:
        raise RobotFileError(p, None, too_big)
    return raw


def decode_text(p: Path, raw: bytes) -> str:
    """The text of a robot file: UTF-8 (a leading UTF-8 byte-order mark is dropped)."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise RobotFileError(p, None, "is UTF-16 encoded; robot files are UTF-8 text "
                             "(save it again as UTF-8)")
    nul = raw.find(b"\x00")
    if nul >= 0:
        line = raw.count(b"\n", 0, nul) + 1
        raise RobotFileError(p, None, f"is not a text file (a NUL byte at line {line}, byte "
                             f"offset {nul}); robot files are UTF-8 TOML text")
    try:
        return raw.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise RobotFileError(p, None, f"is not UTF-8: byte 0x{raw[exc.start]:02X} at line "
                             f"{line}, column {col} (byte offset {exc.start}); save the "
                             "file as UTF-8 (a Latin-1 umlaut in a comment is enough)"
                             ) from None
