"""An editor's session: runs after an edit give what a fresh run gives, redoing only the edit."""

from __future__ import annotations

from pathlib import Path

from xabslc import CompileResult, compile_file
from xabslc.codes import BASE
from xabslc.session import Session


def rendered(result: CompileResult) -> list[str]:
    return [d.render() for d in result.diagnostics]


def test_runs_in_a_session_equal_fresh_runs_through_edits(tmp_path: Path) -> None:
    for name, text in BASE.items():
        (tmp_path / name).write_text(text)
    agents = tmp_path / "agents.xabsl"
    buffers: dict[str, str] = {}

    def read(path: str) -> str:
        return buffers.get(path) or Path(path).read_text()

    session = Session(read=read)
    main = str(tmp_path / "main.xabsl")
    edits = [
        BASE["main.xabsl"].replace("goto near;", "goto neer;"),  # an error in the body
        BASE["main.xabsl"].replace("walk(speed", "head.pan = 1; walk(speed"),
        BASE["main.xabsl"].replace("option main {", "option main {\n  float @x;"),  # signature
        BASE["main.xabsl"].replace("{ head.pan = 0;", "{ head.pan = 0"),  # a syntax error
        BASE["main.xabsl"].replace("target state near", "target state near capacity 0"),
        BASE["main.xabsl"],  # within the engine's limits again
        BASE["main.xabsl"],
    ]
    for text in edits:
        buffers[main] = text
        (tmp_path / "main.xabsl").write_text(text)
        assert rendered(compile_file(agents, session=session)) == rendered(compile_file(agents))


def test_a_file_whose_text_is_unchanged_is_not_parsed_again(tmp_path: Path) -> None:
    for name, text in BASE.items():
        (tmp_path / name).write_text(text)
    agents = tmp_path / "agents.xabsl"
    session = Session()
    compile_file(agents, session=session, code=False)
    symbols = str(tmp_path / "symbols.xabsl")
    before = session.parses.parse(symbols, BASE["symbols.xabsl"])
    (tmp_path / "main.xabsl").write_text(BASE["main.xabsl"].replace("500", "400"))
    result = compile_file(agents, session=session, code=False)
    assert result.ok and result.code is None
    assert session.parses.parse(symbols, BASE["symbols.xabsl"]) is before


def test_edits_of_the_namespaces_are_seen_through_the_session(tmp_path: Path) -> None:
    for name, text in BASE.items():
        (tmp_path / name).write_text(text)
    agents = tmp_path / "agents.xabsl"
    session = Session()
    symbols = BASE["symbols.xabsl"]
    edits = [
        symbols.replace("ball.distance", "ball.distanse"),  # names the options use, gone
        symbols.replace("}", '  float input ball.distance "mm";\n}'),  # defined twice
        symbols.replace("float output", "enum colour output"),  # no such enumeration
        symbols,
    ]
    for text in edits:
        (tmp_path / "symbols.xabsl").write_text(text)
        for _ in range(2):  # the second run takes the declarations from the session
            assert rendered(compile_file(agents, session=session)) == rendered(compile_file(agents))


def test_a_file_that_does_not_parse_is_followed_through_the_session(tmp_path: Path) -> None:
    for name, text in BASE.items():
        (tmp_path / name).write_text(text)
    agents = tmp_path / "agents.xabsl"
    session = Session()
    broken = BASE["symbols.xabsl"].replace('"mm";', '"mm"')  # a syntax error
    edits = [
        broken,  # it still writes `ball.distance`: the option's uses are not reported
        broken.replace("ball.distance", "ball.range"),  # now nothing declares it anywhere
        broken,
        BASE["symbols.xabsl"],
    ]
    for text in edits:
        (tmp_path / "symbols.xabsl").write_text(text)
        assert rendered(compile_file(agents, session=session)) == rendered(compile_file(agents))
