"""Types of the C module perception/geometric/percept_glue.c (see perception/geometric/glue.py)."""

from collections.abc import Mapping, Sequence
from typing import Any

from perception.percepts import Percepts

def prepare(
    entry: int,
    arrays: Sequence[tuple[Any, int]],
    layout: tuple[Mapping[str, int], Any, Any, Any, Any, Any, Any, Any],
    classes: Sequence[type],
    names: tuple[Sequence[tuple[str, str] | None], int, Sequence[str]],
) -> object: ...
def perceive(frame: object, camera: object) -> Percepts | int | None: ...
