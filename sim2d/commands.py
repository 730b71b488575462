"""What a controller returns: checking a :class:`~sim2d.controller.Command` quickly, naming
the faulty field when it is wrong, and making overlays safe to log."""

from __future__ import annotations

import math
from numbers import Real
from typing import Any

from sim2d.controller import Command, Kick
from sim2d.robot import KICK_KINDS


class CommandError(ValueError):
    """A controller returned something that is not a valid :class:`Command`."""


def plain(value: Any, depth: int = 0) -> Any:
    """A JSON-ready copy of an overlay (numbers rounded), or TypeError/ValueError."""
    if depth > 6:
        raise ValueError("nested too deeply")
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int | float):
        if not math.isfinite(value):
            raise ValueError(f"{value!r} is not a finite number")
        return round(float(value), 4)
    if isinstance(value, list | tuple):
        return [plain(v, depth + 1) for v in value]
    if isinstance(value, dict):
        return {str(k): plain(v, depth + 1) for k, v in value.items()}
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return plain(value.tolist(), depth + 1)
    raise TypeError(f"cannot log a {type(value).__name__}")


def _finite(value: Any, name: str) -> None:
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
        raise CommandError(f"{name} must be a finite number, got {value!r}")


def check_command(command: Any) -> None:
    """Raise :class:`CommandError` naming the field when ``command`` is not a valid Command."""
    if type(command) is Command:  # the common case, checked quickly
        walk = command.walk
        if type(walk) is tuple and len(walk) == 3:
            a, b, c = walk
            p, t = command.head_pan, command.head_tilt
            if type(a) is float and type(b) is float and type(c) is float:
                if type(p) is float and type(t) is float:
                    total = a + b + c + p + t
                    kick, message = command.kick, command.message
                    if (
                        total - total == 0.0
                        and (kick is None or _kick_ok(kick))
                        and (command.sound is False or command.sound is True)
                        and (message is None or type(message) is bytes)
                        and type(command.overlay) is dict
                        and (command.record is None or type(command.record) is dict)
                    ):
                        return
    _check_command(command)


def _kick_ok(kick: Any) -> bool:
    if type(kick) is not Kick or kick.kind not in KICK_KINDS:
        return False
    strength, direction = kick.strength, kick.direction
    if type(strength) is not float or type(direction) is not float:
        return False
    total = strength + direction
    return total - total == 0.0


def _check_command(command: Any) -> None:
    if not isinstance(command, Command):
        raise CommandError(f"step() must return a Command, got {type(command).__name__}")
    walk = command.walk
    if not isinstance(walk, tuple | list) or len(walk) != 3:
        raise CommandError(f"walk must be (vx, vy, omega), got {walk!r}")
    for name, value in zip(("walk.vx", "walk.vy", "walk.omega"), walk, strict=True):
        _finite(value, name)
    _finite(command.head_pan, "head_pan")
    _finite(command.head_tilt, "head_tilt")
    kick = command.kick
    if kick is not None:
        if not isinstance(kick, Kick):
            raise CommandError(f"kick must be a Kick or None, got {type(kick).__name__}")
        if kick.kind not in KICK_KINDS:
            raise CommandError(f"kick.kind must be one of {KICK_KINDS}, got {kick.kind!r}")
        _finite(kick.strength, "kick.strength")
        _finite(kick.direction, "kick.direction")
    if not isinstance(command.sound, bool):
        raise CommandError(f"sound must be true or false, got {command.sound!r}")
    if command.message is not None and not isinstance(command.message, bytes | bytearray):
        raise CommandError(f"message must be bytes or None, got {type(command.message).__name__}")
    if not isinstance(command.overlay, dict):
        raise CommandError(f"overlay must be a dict, got {type(command.overlay).__name__}")
    if command.record is not None and not isinstance(command.record, dict):
        raise CommandError(f"record must be a dict or None, got {type(command.record).__name__}")
