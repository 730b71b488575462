"""Symbol, enumeration and basic-behaviour declarations of a source tree, via the compiler.

The only module of the runtime that touches ``xabslc``: the replayer needs the declarations
that intermediate code does not carry (input and output symbols, external enumerations, basic
behaviours and their parameters), and takes them from the compiler's checked program model.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from runtime.errors import LoadError
from runtime.graph import BOOLEAN, DECIMAL, Type, enum_type
from runtime.host import Param


@dataclass
class InputDecl:
    name: str
    type: Type
    params: tuple[Param, ...] = ()


@dataclass
class Declarations:
    enumerations: dict[str, list[str]] = field(default_factory=dict)  # external ones only
    inputs: list[InputDecl] = field(default_factory=list)
    outputs: list[tuple[str, Type]] = field(default_factory=list)
    behaviors: dict[str, tuple[Param, ...]] = field(default_factory=dict)


def _type(model_type: Any) -> Type:  # an xabslc.model.Type
    kind = model_type.kind.name  # DECIMAL / BOOLEAN / ENUM
    if kind == "DECIMAL":
        return DECIMAL
    if kind == "BOOLEAN":
        return BOOLEAN
    return enum_type(model_type.enum)


def load_declarations(agents_file: Path | str) -> Declarations:
    """Declarations of ``agents_file`` and everything it includes."""
    from xabslc import compile_file

    try:
        result = compile_file(agents_file, lint=False)
    except Exception as error:  # the compiler's own failure must not look like ours
        raise LoadError(f"the compiler failed on {agents_file}: {error!r}") from error
    program = result.model
    if program is None:
        errors = "\n".join(str(d) for d in result.errors)
        raise LoadError(f"cannot read the declarations of {agents_file}:\n{errors}")
    found = Declarations()
    for enum in program.enumerations.values():
        if not enum.internal:
            found.enumerations[enum.name] = list(enum.values)
    for symbol in program.symbols:
        kind = symbol.kind.name
        if kind == "INPUT":
            params = tuple(Param(p.name, _type(p.type)) for p in symbol.parameters)
            found.inputs.append(InputDecl(symbol.name, _type(symbol.type), params))
        elif kind == "OUTPUT":
            found.outputs.append((symbol.name, _type(symbol.type)))
    for behavior in program.behaviors.values():
        found.behaviors[behavior.name] = tuple(
            Param(p.name, _type(p.type)) for p in behavior.parameters
        )
    return found
