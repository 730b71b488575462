"""Binding an option graph to a host's registrations: the tables the generated code indexes.

Every name of the code is looked up here; the generated Python only ever sees the indices
into these tables, never a name of the code.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from runtime.graph import Graph, Kind, Type
from runtime.host import Enumeration, Host, Param, default_value


@dataclass
class Slot:
    """An output or internal symbol: engine-held (``store`` index) or host setter/getter."""

    name: str
    type: Type
    internal: bool
    index: int  # into the slot table
    store: int | None  # index into the engine's value list, None for setter/getter outputs
    initial: Any = None


@dataclass
class InputSlot:
    name: str
    type: Type
    index: int
    function: bool
    params: tuple[Param, ...]
    store: int | None  # index into the engine's input values when a variable


@dataclass
class Tables:
    """Everything the generated code is bound to, by index."""

    enums: dict[str, Enumeration]
    enum_index: dict[str, int] = field(default_factory=dict)  # enumeration name -> index
    elements: dict[str, tuple[str, int]] = field(default_factory=dict)  # element -> (enum, value)
    inputs: dict[str, InputSlot] = field(default_factory=dict)
    slots: dict[str, Slot] = field(default_factory=dict)  # internals shadow outputs
    behaviors: dict[str, int] = field(default_factory=dict)  # basic behaviour -> index
    problems: dict[tuple[str, str], str] = field(default_factory=dict)
    input_values: int = 0
    stored_values: int = 0

    def problem(self, what: str, name: str, text: str) -> None:
        self.problems.setdefault((what, name), text)


def link_tables(graph: Graph, host: Host) -> Tables:
    enums: dict[str, Enumeration] = dict(host.enumerations)
    tables = Tables(enums)
    for decl in graph.enumerations:
        if decl.name in enums:
            tables.problem(
                "enum",
                decl.name,
                f"enumeration {decl.name}: internal in the code, so the host must not register it",
            )
        enums[decl.name] = Enumeration(
            decl.name, {e: i for i, e in enumerate(decl.elements)}, internal=True
        )
    owners: dict[str, list[str]] = {}
    for index, enum in enumerate(enums.values()):
        tables.enum_index[enum.name] = index
        for element, value in enum.values.items():
            owners.setdefault(element, []).append(enum.name)
            tables.elements.setdefault(element, (enum.name, value))
    for element, names in owners.items():
        if len(names) > 1:
            del tables.elements[element]  # ambiguous without context; resolved per enumeration
    for internal in graph.internals:
        user = f"used by internal symbol {internal.name}"
        if not _enum_known(tables, enums, internal.type, user):
            continue
        initial = default_value(internal.type, enums)
        tables.slots[internal.name] = Slot(
            internal.name, internal.type, True, len(tables.slots), tables.stored_values, initial
        )
        tables.stored_values += 1
    for output in host.outputs.values():
        if output.name in tables.slots:
            continue
        if not _enum_known(tables, enums, output.type, f"type of output symbol {output.name}"):
            continue
        store = None if output.setter else tables.stored_values
        if store is not None:
            tables.stored_values += 1
        tables.slots[output.name] = Slot(
            output.name, output.type, False, len(tables.slots), store, output.initial
        )
    for symbol in host.inputs.values():
        if not _enum_known(tables, enums, symbol.type, f"type of input symbol {symbol.name}"):
            continue
        store = None if symbol.function else tables.input_values
        if store is not None:
            tables.input_values += 1
        tables.inputs[symbol.name] = InputSlot(
            symbol.name,
            symbol.type,
            len(tables.inputs),
            symbol.function is not None,
            symbol.params,
            store,
        )
    for index, name in enumerate(host.behaviors):
        tables.behaviors[name] = index
    return tables


def _enum_known(tables: Tables, enums: dict[str, Enumeration], type_: Type, user: str) -> bool:
    """False (and the problem noted) when ``type_`` is an enumeration nobody registered."""
    if type_.kind is Kind.ENUM and type_.enum not in enums:
        tables.problem(
            "enum", type_.enumeration, f"enumeration {type_.enum}: {user}, not registered"
        )
        return False
    return True
