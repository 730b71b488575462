"""The checks ``python -m behaviors`` makes before kick-off, each naming the option at fault.

A match runs for minutes; everything that can be wrong with its command line (a value out of
range, a behaviour folder that is not there, an output path that cannot be written) is found
here first and raised as a :class:`~sim2d.config.ConfigError` whose path is the option.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from behaviors.match import MatchSpec
from behaviors.tournament import check_results_file
from sim2d.config import ConfigError, RulesConfig
from sim2d.outputs import LOG_EXTENSIONS, VIDEO_EXTENSIONS, check_output

# which command-line option sets each configuration value MatchSpec.config() builds
_OPTION_OF = {"rules.halves": "--halves", "radio.loss": "--radio-loss"}


def check_options(ns: argparse.Namespace) -> None:
    """Every option of ``match`` or ``tournament`` that can be checked without compiling."""
    check_behavior_folder(ns.home, "--home")
    check_behavior_folder(ns.away, "--away")
    if ns.command == "match":
        check_outputs(ns)
        match_spec(ns, ns.seed, "--seed")
        return
    for option, value in (("--matches", ns.matches), ("--jobs", ns.jobs)):
        if value < 1:
            raise ConfigError(option, f"{value} must be at least 1")
    if ns.retries < 0:
        raise ConfigError("--retries", f"{ns.retries} must be 0 or more")
    if ns.resume and ns.out is None:
        raise ConfigError("--resume", "needs --out FILE, the results to continue")
    check_results_file(ns, match_spec(ns, ns.first_seed, "--first-seed"))


def check_behavior_folder(path: str, option: str) -> None:
    """A behaviour folder (or agents file) that exists, else ConfigError naming ``option``."""
    p = Path(path)
    if p.is_dir():
        if not (p / "agents.xabsl").is_file():
            raise ConfigError(option, f"{path}: the folder holds no agents.xabsl")
    elif not p.is_file():
        raise ConfigError(option, f"{path}: no such behaviour folder")


def check_outputs(ns: argparse.Namespace) -> None:
    """The ``--log`` and ``--video`` paths of a match, before it is played."""
    if getattr(ns, "log", None):
        check_output(ns.log, "--log", LOG_EXTENSIONS)
    if getattr(ns, "video", None):
        check_output(ns.video, "--video", VIDEO_EXTENSIONS)


def match_spec(ns: argparse.Namespace, seed: int, seed_option: str, **extra: object) -> MatchSpec:
    """The match the options describe; ConfigError names the option of any bad value."""
    if seed < 0:
        raise ConfigError(seed_option, f"{seed} must be a non-negative integer")
    if not ns.duration > 0:  # also refuses nan
        raise ConfigError("--duration", f"{ns.duration} must be positive")
    if ns.halves < 1:
        raise ConfigError("--halves", f"{ns.halves} must be at least 1")
    spec = MatchSpec(
        home=ns.home,
        away=ns.away,
        seed=seed,
        duration=ns.duration,
        halves=ns.halves,
        perception=ns.perception,
        radio_loss=ns.radio_loss,
        acoustic=not ns.no_acoustic,
        **extra,  # type: ignore[arg-type]
    )
    try:
        spec.config()
    except ConfigError as exc:
        if exc.path == "rules.half_duration":
            low, high = _range(RulesConfig, "half_duration")
            raise ConfigError(
                "--duration",
                f"{ns.duration:g} s over {_halves(ns.halves)} is {ns.duration / ns.halves:g} s "
                f"a half; a half lasts {low:g} to {high:g} s",
            ) from None
        option = _OPTION_OF.get(exc.path)
        if option is None:
            raise
        raise ConfigError(option, str(exc).split(": ", 1)[1]) from None
    return spec


def _halves(count: int) -> str:
    return f"{count} half" if count == 1 else f"{count} halves"


def _range(section: type, name: str) -> tuple[float, float]:
    field = next(f for f in dataclasses.fields(section) if f.name == name)
    low, high = field.metadata["range"]
    return float(low), float(high)
