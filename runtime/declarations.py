"""Symbol, enumeration and basic-behaviour declarations of a source tree, via the compiler.

The only module of the runtime that touches ``xabslc``: the replayer and the behaviour tests
need the declarations that intermediate code does not carry (input and output symbols, external
enumerations, basic behaviours and their parameters), and take them from the compiler's checked
program model; the behaviour tests also take the intermediate code from it.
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


def _type(model_type: object) -> Type:
    kind = model_type.kind.name  # DECIMAL / BOOLEAN / ENUM
    if kind == "DECIMAL":
        return DECIMAL
    if kind == "BOOLEAN":
        return BOOLEAN
    return enum_type(model_type.enum)


def load_declarations(agents_file: Path | str) -> Declarations:
    """Declarations of ``agents_file`` and everything it includes."""
    return _compile(agents_file, need_code=False)[1]


def compile_behaviour(agents_file: Path | str) -> tuple[str, Declarations]:
    """The intermediate code of ``agents_file`` and its declarations (LoadError: it does not
    compile; the message holds the compiler's diagnostics)."""
    code, found = _compile(agents_file, need_code=True)
    assert code is not None
    return code, found


def _compile(agents_file: Path | str, need_code: bool) -> tuple[str | None, Declarations]:
    from xabslc import compile_file

    try:
        result = compile_file(agents_file, lint=False)
    except Exception as error:  # the compiler's own failure must not look like ours
        raise LoadError(f"the compiler failed on {agents_file}: {error!r}") from error
    program = result.model
    if program is None or (need_code and result.code is None):
        errors = "\n".join(str(d) for d in result.errors)
        what = "compile" if need_code else "read the declarations of"
        raise LoadError(f"cannot {what} {agents_file}:\n{errors}")
    return result.code, _declarations(program)


def _declarations(program: Any) -> Declarations:  # xabslc.model.Program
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
