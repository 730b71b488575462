"""Small hand-written intermediate code for the runtime tests."""

from __future__ import annotations

from runtime import Host


def dat(*lines: str, title: str = "Test") -> str:
    """Intermediate code from its lines (tokens may share a line), CR LF ended."""
    return "\r\n".join([f"// Intermediate code for the agents of {title}", "", *lines]) + "\r\n"


def one_state(count: int, *actions: str, decision: str = "t s", internals: tuple = ()) -> str:
    """Option ``root`` (agent ``main``) with one state ``s`` and ``count`` action items."""
    return dat(
        "0",
        str(len(internals)),
        *internals,
        "1",
        "root 0",
        "1",
        "s n",
        "s",
        "0",
        str(count),
        *actions,
        decision,
        "1",
        "main root",
    )


def host_with(**outputs: object) -> Host:
    host = Host()
    for name, kind in outputs.items():
        host.output(name, kind)
    return host
