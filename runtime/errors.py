"""Errors of the runtime; each carries the place or the names it is about."""

from __future__ import annotations


class RuntimeEngineError(Exception):
    """Base class of every error the runtime raises on purpose."""


class CodeError(RuntimeEngineError):
    """Intermediate code that cannot be read: names the source, line and token at fault."""

    def __init__(self, source: str, line: int, token: str | None, message: str) -> None:
        self.source, self.line, self.token, self.message = source, line, token, message
        at = f" at {token!r}" if token is not None else " at end of code"
        super().__init__(f"{source}:{line}: {message}{at}")


class LoadError(RuntimeEngineError):
    """Readable code that cannot run: loops, unknown states, type mismatches."""


class MissingRegistrations(LoadError):
    """Every name the code uses that the host has not registered (or registered differently).

    ``names`` pairs each problem with what it is about: (``"input"``, ``"ball.height"``); the
    kinds are input, output, behavior, enum, element, option, param and type.
    """

    def __init__(self, problems: list[str], names: list[tuple[str, str]] | None = None) -> None:
        self.problems = problems
        self.names = names or []
        lines = "\n".join(f"  - {p}" for p in problems)
        super().__init__(f"{len(problems)} registration problem(s):\n{lines}")


class RegistrationError(RuntimeEngineError):
    """A registration the host makes that is itself wrong (a name twice, a bad type)."""


class ExecutionError(RuntimeEngineError):
    """An error while executing, naming the option and state."""


class MessageError(RuntimeEngineError):
    """A team message that is malformed or does not belong to this behaviour."""


class FileError(LoadError):
    """A file that cannot be read: missing, not a regular file, or larger than its limit."""
