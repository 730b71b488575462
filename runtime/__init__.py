"""runtime: the XABSL engine executing intermediate code (.dat) as the original C++ engine does.

>>> host = Host(); host.input("x", float); host.output("y", float)
>>> engine = Engine(dat_text, host)
>>> engine.set_input("x", 2.0); engine.execute(now=0); engine.outputs["y"]
"""

from runtime.coop import TeamMessage, TeamSettings, decode_message, encode_message
from runtime.engine import Engine
from runtime.errors import (
    CodeError,
    ExecutionError,
    LoadError,
    MessageError,
    MissingRegistrations,
    RegistrationError,
    RuntimeEngineError,
)
from runtime.graph import BOOLEAN, DECIMAL, Graph, Kind, Type, enum_type
from runtime.host import Host
from runtime.reader import read_code
from runtime.trace import Activation, BehaviorEntry, InputCall, OptionEntry, TickRecord, read_trace

__all__ = [
    "BOOLEAN",
    "DECIMAL",
    "Activation",
    "BehaviorEntry",
    "CodeError",
    "Engine",
    "ExecutionError",
    "Graph",
    "Host",
    "InputCall",
    "Kind",
    "LoadError",
    "MessageError",
    "MissingRegistrations",
    "OptionEntry",
    "RegistrationError",
    "RuntimeEngineError",
    "TeamMessage",
    "TeamSettings",
    "TickRecord",
    "Type",
    "decode_message",
    "encode_message",
    "enum_type",
    "read_code",
    "read_trace",
]
