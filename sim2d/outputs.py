"""Output paths checked before a long run: a known extension and a folder that can be written.

Every command that writes a log or a video after minutes of simulation calls
:func:`check_output` first, so a mistyped path fails at once, with the option's name, instead
of losing the run. Log and video folders are treated alike: the folder must already exist.
"""

from __future__ import annotations

import os
from pathlib import Path

from sim2d.config import ConfigError

LOG_EXTENSIONS = (".jsonl", ".jsonl.gz")
VIDEO_EXTENSIONS = (".mp4", ".gif")


def check_output(path: str | os.PathLike[str], option: str, extensions: tuple[str, ...]) -> Path:
    """``path`` if a file with a known extension can be written there, else ConfigError.

    ``option`` names the setting at fault in the message (``--log``); ``extensions`` are the
    accepted endings, compared case-insensitively.
    """
    target = Path(path)
    known = " or ".join(extensions)
    if not target.name.lower().endswith(extensions):
        raise ConfigError(option, f"{target}: unknown file type (the file must end in {known})")
    if target.is_dir():
        raise ConfigError(option, f"{target} is a folder (a file ending in {known} is wanted)")
    folder = target.parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise ConfigError(option, f"{target}: the folder {folder} {what}")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ConfigError(option, f"{target}: the folder {folder} is not writable")
    if target.exists() and not os.access(target, os.W_OK):
        raise ConfigError(option, f"{target}: the file exists and is not writable")
    return target
