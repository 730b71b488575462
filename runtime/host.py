"""What the host registers before loading: enumerations, symbols and basic behaviours.

Values cross the boundary in Python form: decimals as ``float``, booleans as ``bool`` and
enumerated values as their full element names (``"role.goalie"``; the integer value is accepted
too). Callables receive their parameters positionally in declaration order.

    host = Host()
    host.enumeration("role", ["striker", "goalie"])          # values 0, 1
    host.input("ball.distance", float)                       # a variable the engine holds
    host.input("ball.seen", bool, lambda: world.ball_seen)   # a function
    host.input("dist", float, lambda x, y: math.hypot(x, y), params={"x": float, "y": float})
    host.output("head.mode", "role")                         # engine-held, readable afterwards

    @host.behavior("walk", params={"speed": float, "fast": bool})
    def walk(speed: float, fast: bool) -> None: ...
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar, overload

from runtime.errors import RegistrationError
from runtime.graph import BOOLEAN, DECIMAL, Kind, Type, enum_type

TypeSpec = Type | type | str  # Type, ``float``, ``bool`` or an enumeration name
ParamSpec = Mapping[str, TypeSpec] | Iterable[tuple[str, TypeSpec]]
Function = TypeVar("Function", bound=Callable[..., Any])


def as_type(spec: TypeSpec, what: str) -> Type:
    """``float`` / ``bool`` / an enumeration name / a Type, as a Type."""
    if isinstance(spec, Type):
        return spec
    if spec is float or spec is int:
        return DECIMAL
    if spec is bool:
        return BOOLEAN
    if isinstance(spec, str) and spec:
        return enum_type(spec.removeprefix("enum ").strip())
    raise RegistrationError(f"{what}: {spec!r} is not a type (use float, bool or an enum name)")


@dataclass(frozen=True)
class Param:
    name: str  # full name: ``walk.speed``
    type: Type


def as_params(owner: str, params: ParamSpec) -> tuple[Param, ...]:
    items = params.items() if isinstance(params, Mapping) else params
    result: list[Param] = []
    for name, spec in items:
        full = name if name.startswith(owner + ".") else f"{owner}.{name}"
        if any(p.name == full for p in result):
            raise RegistrationError(f"parameter {full} is declared twice")
        result.append(Param(full, as_type(spec, f"parameter {full}")))
    return tuple(result)


@dataclass
class Enumeration:
    name: str
    values: dict[str, int]  # full element name -> integer value, in registration order
    internal: bool = False


@dataclass
class InputSymbol:
    name: str
    type: Type
    function: Callable[..., Any] | None  # None: a variable held by the engine
    initial: Any = None
    params: tuple[Param, ...] = ()


@dataclass
class OutputSymbol:
    name: str
    type: Type
    initial: Any = None
    setter: Callable[[Any], None] | None = None
    getter: Callable[[], Any] | None = None


@dataclass
class BasicBehavior:
    name: str
    function: Callable[..., Any]
    params: tuple[Param, ...] = ()


@dataclass
class Host:
    """The registrations of one robot's host; hand it to ``Engine``."""

    enumerations: dict[str, Enumeration] = field(default_factory=dict)
    inputs: dict[str, InputSymbol] = field(default_factory=dict)
    outputs: dict[str, OutputSymbol] = field(default_factory=dict)
    behaviors: dict[str, BasicBehavior] = field(default_factory=dict)

    def enumeration(self, name: str, elements: Iterable[str] | Mapping[str, int]) -> None:
        """Elements in order get 0, 1, 2...; a mapping gives explicit values.

        Element names may be short (``goalie``) or full (``role.goalie``)."""
        if name in self.enumerations:
            raise RegistrationError(f"enumeration {name} is registered twice")
        pairs = elements.items() if isinstance(elements, Mapping) else enumerate_items(elements)
        values: dict[str, int] = {}
        for element, value in pairs:
            full = element if element.startswith(name + ".") else f"{name}.{element}"
            if full in values:
                raise RegistrationError(f"element {full} of enumeration {name} is registered twice")
            if not isinstance(value, int) or isinstance(value, bool):
                raise RegistrationError(f"element {full}: value {value!r} is not an integer")
            values[full] = value
        if not values:
            raise RegistrationError(f"enumeration {name} has no elements")
        self.enumerations[name] = Enumeration(name, values)

    def input(
        self,
        name: str,
        type: TypeSpec,
        source: Callable[..., Any] | Any = None,
        *,
        params: ParamSpec = (),
    ) -> None:
        """A variable (``source`` is its initial value) or a function (``source`` callable)."""
        if name in self.inputs:
            raise RegistrationError(f"input symbol {name} is registered twice")
        declared = as_params(name, params)
        function = source if callable(source) else None
        if declared and function is None:
            raise RegistrationError(f"input symbol {name} has parameters, so it needs a function")
        initial = None if function else source
        self.inputs[name] = InputSymbol(
            name, as_type(type, f"input {name}"), function, initial, declared
        )

    def output(
        self,
        name: str,
        type: TypeSpec,
        initial: Any = None,
        *,
        setter: Callable[[Any], None] | None = None,
        getter: Callable[[], Any] | None = None,
    ) -> None:
        """Engine-held (read it with ``Engine.outputs``) or a setter/getter pair of the host."""
        if name in self.outputs:
            raise RegistrationError(f"output symbol {name} is registered twice")
        if (setter is None) != (getter is None):
            raise RegistrationError(f"output symbol {name} needs both a setter and a getter")
        self.outputs[name] = OutputSymbol(
            name, as_type(type, f"output {name}"), initial, setter, getter
        )

    @overload
    def behavior(
        self, name: str, function: None = None, *, params: ParamSpec = ()
    ) -> Callable[[Function], Function]: ...

    @overload
    def behavior(self, name: str, function: Function, *, params: ParamSpec = ()) -> Function: ...

    def behavior(
        self, name: str, function: Callable[..., Any] | None = None, *, params: ParamSpec = ()
    ) -> Any:
        """Register a basic behaviour; without ``function`` this is a decorator."""
        declared = as_params(name, params)

        def register(fn: Callable[..., Any]) -> Callable[..., Any]:
            if name in self.behaviors:
                raise RegistrationError(f"basic behaviour {name} is registered twice")
            self.behaviors[name] = BasicBehavior(name, fn, declared)
            return fn

        return register if function is None else register(function)

    def add(self, behavior: Any) -> None:
        """Register a basic behaviour object with ``name``, ``parameters`` and ``execute``."""
        self.behavior(behavior.name, behavior.execute, params=getattr(behavior, "parameters", ()))


def enumerate_items(elements: Iterable[str]) -> Iterable[tuple[str, int]]:
    return ((element, index) for index, element in enumerate(elements))


def default_value(type_: Type, enumerations: Mapping[str, Enumeration]) -> Any:
    """0.0 / False / the element with value 0 (else the first) of the enumeration."""
    if type_.kind is Kind.DECIMAL:
        return 0.0
    if type_.kind is Kind.BOOLEAN:
        return False
    values = enumerations[type_.enumeration].values
    return 0 if 0 in values.values() else next(iter(values.values()))
