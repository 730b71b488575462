"""Bounded reading of the files the runtime is handed (intermediate code, scenarios, traces).

Only regular files are read (a FIFO would block, a device never ends) and never more than a
limit, so a hostile path costs an error line, not the machine's memory.
"""

from __future__ import annotations

import os
import stat

from runtime.errors import FileError

MAX_CODE_BYTES = 64 * 1024 * 1024  # an intermediate code file
MAX_SCENARIO_BYTES = 16 * 1024 * 1024  # a run case's scenario.json
MAX_TRACE_BYTES = 256 * 1024 * 1024  # a run case's trace.jsonl


def read_bounded(path: str | os.PathLike[str], limit: int) -> bytes:
    """The bytes of the regular file ``path``; FileError when it is not one or is too large."""
    name = os.fspath(path)
    try:
        info = os.stat(name)
        if not stat.S_ISREG(info.st_mode):
            raise FileError(f"{name} is {_kind(info.st_mode)}, not a regular file")
        if info.st_size > limit:
            raise FileError(f"{name}: {info.st_size} bytes is too large (at most {limit})")
        with open(name, "rb") as f:
            data = f.read(limit + 1)
    except OSError as error:
        raise FileError(f"{name}: {error.strerror or error}") from None
    except ValueError as error:  # a NUL byte in the path
        raise FileError(f"{name!r}: {error}") from None
    if len(data) > limit:
        raise FileError(f"{name}: the file is too large (at most {limit} bytes)")
    return data


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "a special file"
