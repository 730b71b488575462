"""Stable codes for the compiler's diagnostics, each with an explanation and an example.

The table below is the one place codes are assigned: a diagnostic's code follows from its
message, matched against the message templates of each entry (``{}`` stands for a name, a type
or any other text the message names). Codes are never reused: a code whose diagnostic is gone
stays out of the table, and a new diagnostic takes the next free number of its group.

Every entry carries an example: the files of a small program (``BASE`` with the entry's files in
place of its own) that produces the code, and the replacements that fix it. ``xabslc --explain
CODE`` prints them; the test suite compiles both.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import cache

BASE: dict[str, str] = {
    "agents.xabsl": """\
include "symbols.xabsl";
include "moves.xabsl";
include "main.xabsl";

agent robot("Robot", main);
""",
    "symbols.xabsl": """\
namespace robot("Robot") {
  float input ball.distance "mm";
  float output head.pan "deg";
}
""",
    "moves.xabsl": """\
namespace moves("Moves") {
  behavior walk { float speed "mm/s"; }
}
""",
    "main.xabsl": """\
option main {
  initial state watch {
    decision {
      if (ball.distance < 500)
        goto near;
      else
        stay;
    }
    action { head.pan = 0; walk(speed = 100); }
  }
  target state near {
    decision { if (ball.distance > 800) goto watch; else stay; }
    action { head.pan = 30; walk(speed = 0); }
  }
}
""",
}
"""The example program every entry varies: error-free and without warnings."""

_MAIN = BASE["main.xabsl"]


def _main(*pairs: str) -> dict[str, str]:
    """The base option with pieces of text replaced: old, new, old, new, ..."""
    text = _MAIN
    for old, new in zip(pairs[::2], pairs[1::2], strict=True):
        assert old in text, old
        text = text.replace(old, new, 1)
    return {"main.xabsl": text}


def _symbols(extra: str) -> dict[str, str]:
    """The base symbols with declarations added at the end of the namespace."""
    text = BASE["symbols.xabsl"]
    return {"symbols.xabsl": text.replace("\n}", "\n" + extra + "}", 1)}


_CHAIN = 401  # options in a chain one longer than the engine runs


def _chain(length: int) -> tuple[dict[str, str], tuple[tuple[str, str, str], ...]]:
    """An example of ``length`` options each calling the next, below the root option, and
    its fix: the chain cut short (the cut-off files no longer included)."""
    files: dict[str, str] = {}
    for i in range(length):
        call = f"step{i + 1}();" if i + 1 < length else "walk(speed = 0);"
        files[f"step{i}.xabsl"] = (
            f"option step{i} {{\n  initial state go {{\n    action {{ {call} }}\n  }}\n}}\n"
        )
    includes = "".join(f'include "step{i}.xabsl";\n' for i in range(length))
    agents = BASE["agents.xabsl"].replace(
        'include "main.xabsl";\n', 'include "main.xabsl";\n' + includes
    )
    main = _MAIN.replace("walk(speed = 0);", "step0();")
    cut = "".join(f'include "step{i}.xabsl";\n' for i in range(3, length))
    fix = (
        ("agents.xabsl", cut, ""),
        ("step2.xabsl", "step3();", "walk(speed = 0);"),
    )
    return {"agents.xabsl": agents, "main.xabsl": main, **files}, fix


@dataclass(frozen=True)
class Code:
    code: str  # XABSL and four digits
    severity: str  # "error" | "warning" | "note"
    title: str  # a short name for the kind of fault
    messages: tuple[str, ...]  # the message templates; `{}` stands for any text
    explanation: str
    fault: dict[str, str]  # files in place of the base program's
    fix: tuple[tuple[str, str, str], ...]  # (file, text, replacement) applied to the fault
    also: dict[str, str] = field(default_factory=dict)  # files only the fix adds

    def fault_files(self) -> dict[str, str]:
        """Every file of the faulty example."""
        return {**BASE, **self.fault}

    def fixed_files(self) -> dict[str, str]:
        """Every file of the fixed example."""
        files = {**self.fault_files(), **self.also}
        for name, old, new in self.fix:
            assert old in files[name], (self.code, old)
            files[name] = files[name].replace(old, new, 1)
        return files

    def changed_files(self) -> list[str]:
        """The example's files that differ from the base program, in the base's order."""
        names = [*BASE, *(n for n in self.fault if n not in BASE)]
        fixed = self.fixed_files()
        return [n for n in names if n in self.fault or fixed.get(n) != BASE.get(n)]


CODES: tuple[Code, ...] = (
    # ---- files and syntax: 00xx --------------------------------------------------------
    Code(
        "XABSL0001",
        "error",
        "a source file cannot be read",
        ("cannot read `{}`: {}", "cannot read included file `{}`: {}"),
        "The agents file or a file it includes could not be opened. An include's path is "
        "relative to the folder of the file that includes it, not to the folder the compiler "
        "runs in.",
        {"agents.xabsl": BASE["agents.xabsl"].replace('"moves.xabsl"', '"move.xabsl"')},
        (("agents.xabsl", '"move.xabsl"', '"moves.xabsl"'),),
    ),
    Code(
        "XABSL0002",
        "error",
        "a file is included twice",
        ("`{}` is included twice",),
        "One file includes the same path twice. Each file is read once; remove the second include.",
        {
            "agents.xabsl": BASE["agents.xabsl"].replace(
                'include "main.xabsl";', 'include "main.xabsl";\ninclude "main.xabsl";'
            )
        },
        (
            (
                "agents.xabsl",
                'include "main.xabsl";\ninclude "main.xabsl";',
                'include "main.xabsl";',
            ),
        ),
    ),
    Code(
        "XABSL0003",
        "error",
        "an included file is not a source file",
        ("included file `{}` does not end in `.xabsl`",),
        "Only XABSL source files can be included, and their names end in `.xabsl` (or `.yabsl`).",
        {"agents.xabsl": BASE["agents.xabsl"].replace('"moves.xabsl"', '"moves.txt"')},
        (("agents.xabsl", '"moves.txt"', '"moves.xabsl"'),),
    ),
    Code(
        "XABSL0004",
        "error",
        "a comment, string or range is never closed",
        ("comment is never closed", "string is never closed", "range is never closed"),
        'A `/*` comment needs its `*/`, a string its closing `"` and a range its `]`. The '
        "rest of the file cannot be read until the opening character is closed.",
        _main("head.pan = 0;", "head.pan = 0; /* straight ahead"),
        (("main.xabsl", "/* straight ahead", "/* straight ahead */"),),
    ),
    Code(
        "XABSL0005",
        "error",
        "an illegal character",
        ("illegal character `{}`", "`*/` outside a comment"),
        "The character cannot begin any token of the language. Numbers need a digit before "
        "the point (`0.5`, not `.5`), and names are made of letters, digits, `_` and `.`.",
        _main("head.pan = 0;", "head.pan = .5;"),
        (("main.xabsl", "head.pan = .5;", "head.pan = 0.5;"),),
    ),
    Code(
        "XABSL0006",
        "error",
        "a syntax error",
        (
            "unexpected `{}`",
            "unexpected end of file",
            "unexpected documentation comment",
            "unexpected initial comment",
        ),
        "The parser met a token that cannot come at this place. The hint says what could "
        "have come instead; a missing `;` at the end of the line before is the usual cause. "
        "The file is left out of the program, so errors about the names it declares are not "
        "reported until it parses.",
        _main("head.pan = 0; walk", "head.pan = 0\n      walk"),
        (("main.xabsl", "head.pan = 0\n", "head.pan = 0;\n"),),
    ),
    Code(
        "XABSL0007",
        "error",
        "a file declares nothing",
        ("the file declares nothing",),
        "Every source file holds one namespace, one option or the agents (after its "
        "includes). A file with nothing to declare should not be included.",
        {
            "empty.xabsl": "// nothing here yet\n",
            "agents.xabsl": BASE["agents.xabsl"].replace(
                'include "main.xabsl";', 'include "main.xabsl";\ninclude "empty.xabsl";'
            ),
        },
        (("agents.xabsl", '\ninclude "empty.xabsl";', ""),),
    ),
    Code(
        "XABSL0008",
        "error",
        "an expression nested too deeply",
        ("an expression or decision tree is nested too deeply to compile",),
        "An expression or decision tree is so deep (tens of thousands of levels) that the "
        "compiler cannot follow it. Split long chains such as `a + b + c + ...` over internal "
        "symbols.",
        _main("head.pan = 0;", "head.pan = " + "- " * 30000 + "1;"),
        (("main.xabsl", "- " * 30000 + "1;", "1;"),),
    ),
    Code(
        "XABSL0009",
        "note",
        "a file was left out because it does not parse",
        (
            "the other files were checked without this file's declarations "
            "(errors about names it declares are left out until it parses)",
        ),
        "When one file has a syntax error, the compiler still checks the other files, leaving "
        "out what the broken file declares: names it declares are not reported as unknown. "
        "Fix the syntax error, and the rest of the program is checked in full.",
        _main("head.pan = 30; walk(speed = 0); }", "head.pan = 30 walk(speed = 0); }"),
        (("main.xabsl", "head.pan = 30 walk", "head.pan = 30; walk"),),
    ),
    # ---- declarations: 01xx ------------------------------------------------------------
    Code(
        "XABSL0101",
        "error",
        "a name is defined more than once",
        (
            "enumeration `{}` is defined more than once",
            "value `{}` is defined more than once",
            "parameter `{}` is defined more than once",
            "constant `{}` is defined more than once",
            "input symbol `{}` is defined more than once",
            "output symbol `{}` is defined more than once",
            "internal symbol `{}` is defined more than once",
            "basic behaviour `{}` is defined more than once",
            "agent `{}` is defined more than once",
            "option `{}` is defined more than once",
            "state `{}` is defined more than once",
        ),
        "Enumerations, their values, constants, symbols of one kind, basic behaviours, "
        "options, agents, the parameters of one declaration and the states of one option each "
        "need a name of their own. An input and an output symbol may share a name.",
        _symbols('  float input ball.distance "mm";\n'),
        (("symbols.xabsl", '  float input ball.distance "mm";\n}', "}"),),
    ),
    Code(
        "XABSL0102",
        "error",
        "agents declared in a second file",
        ("agents are already declared in `{}`",),
        "Only the agents file, the one given to the compiler, declares agents. Move the "
        "agent declarations of other files into it.",
        {
            "team.xabsl": 'agent keeper("Keeper", main);\n',
            "agents.xabsl": BASE["agents.xabsl"].replace(
                'include "main.xabsl";', 'include "main.xabsl";\ninclude "team.xabsl";'
            ),
        },
        (
            ("agents.xabsl", '\ninclude "team.xabsl";', ""),
            (
                "agents.xabsl",
                'agent robot("Robot", main);',
                'agent robot("Robot", main);\nagent keeper("Keeper", main);',
            ),
        ),
    ),
    Code(
        "XABSL0103",
        "error",
        "no agent is declared",
        ("no agent is declared",),
        'A program needs at least one agent: `agent name("Title", root_option);` in the agents '
        "file names the option the engine starts from.",
        {"agents.xabsl": BASE["agents.xabsl"].replace('\nagent robot("Robot", main);\n', "")},
        (
            (
                "agents.xabsl",
                'include "main.xabsl";',
                'include "main.xabsl";\n\nagent robot("Robot", main);',
            ),
        ),
    ),
    Code(
        "XABSL0104",
        "error",
        "an agent's option does not exist",
        ("no option `{}` for agent `{}`",),
        "An agent names its root option, which must be declared in one of the included files.",
        {"agents.xabsl": BASE["agents.xabsl"].replace("main);", "mian);")},
        (("agents.xabsl", "mian);", "main);"),),
    ),
    Code(
        "XABSL0105",
        "error",
        "an empty namespace",
        ("namespace `{}` declares nothing",),
        "A namespace holds symbols, constants and enumerations, or basic behaviours; an empty "
        "one has no use.",
        {"moves.xabsl": 'namespace moves("Moves") {\n}\n'},
        (("moves.xabsl", "{\n}", '{\n  behavior walk { float speed "mm/s"; }\n}'),),
    ),
    Code(
        "XABSL0106",
        "error",
        "a namespace mixes symbols and basic behaviours",
        ("namespace `{}` mixes symbols and basic behaviours",),
        "A namespace holds either symbols (with constants and enumerations) or basic "
        "behaviours. Put each kind into a namespace of its own.",
        _symbols("  behavior stand {}\n"),
        (
            ("symbols.xabsl", "  behavior stand {}\n", ""),
            ("moves.xabsl", "\n}", "\n  behavior stand {}\n}"),
        ),
    ),
    Code(
        "XABSL0107",
        "error",
        "an enumeration does not exist",
        ("no enumeration `{}`",),
        "An enumerated symbol or parameter names its enumeration, which must be declared in "
        "some namespace: `enum name { value, ... };`.",
        {
            **_symbols("  enum colour input team.colour;\n"),
            **_main("if (ball.distance < 500)", "if (ball.distance < 500 && team.colour == red)"),
        },
        (
            (
                "symbols.xabsl",
                "  enum colour input",
                "  enum colour { red, blue };\n  enum colour input",
            ),
        ),
    ),
    Code(
        "XABSL0108",
        "error",
        "parameters on an output or internal symbol",
        ("an output symbol cannot take parameters", "an internal symbol cannot take parameters"),
        "Only input symbols take parameters (the platform computes them from the arguments). "
        "An output or internal symbol holds one value.",
        {"symbols.xabsl": BASE["symbols.xabsl"].replace('"deg";', '"deg" (float speed;);')},
        (("symbols.xabsl", '"deg" (float speed;);', '"deg";'),),
    ),
    Code(
        "XABSL0109",
        "warning",
        "a range or measure on a boolean or enumerated value",
        ("a range or measure on a {} value is ignored",),
        'Ranges (`[0..100]`) and measures (`"mm"`) document decimal values. On a boolean or '
        "enumerated value they mean nothing and are dropped.",
        {
            **_symbols('  bool input ball.seen "mm";\n'),
            **_main("if (ball.distance < 500)", "if (ball.distance < 500 && ball.seen)"),
        },
        (("symbols.xabsl", 'ball.seen "mm";', "ball.seen;"),),
    ),
    # ---- options and states: 02xx ------------------------------------------------------
    Code(
        "XABSL0201",
        "error",
        "an option without an initial state",
        ("option `{}` has no initial state",),
        "An option starts in its initial state when it is activated. Mark exactly one state "
        "`initial state ...`.",
        _main("initial state watch", "state watch"),
        (("main.xabsl", "state watch", "initial state watch"),),
    ),
    Code(
        "XABSL0202",
        "error",
        "an option with two initial states",
        ("option `{}` has a second initial state `{}`",),
        "Only one state of an option can be the one it starts in.",
        _main("target state near", "initial target state near"),
        (("main.xabsl", "initial target state near", "target state near"),),
    ),
    Code(
        "XABSL0203",
        "error",
        "a leading `else` without a common decision",
        ("a decision starts with `else` but the option has no common decision",),
        "A state's decision starts with `else` only to continue the option's common decision. "
        "Without a common decision, remove the `else`.",
        _main("decision {\n      if", "decision {\n      else if"),
        (("main.xabsl", "else if", "if"),),
    ),
    Code(
        "XABSL0204",
        "warning",
        "a decision that ignores the common decision",
        ("the decision does not start with `else` after the common decision",),
        "In an option with a common decision, each state's decision continues it and should "
        "begin with `else`; without it the common decision's last `if` has no `else` branch "
        "written where it is read.",
        _main(
            "option main {\n",
            "option main {\n  common decision {\n    if (ball.distance > 5000)\n"
            "      goto watch;\n  }\n",
        ),
        (
            ("main.xabsl", "decision {\n      if", "decision {\n      else if"),
            (
                "main.xabsl",
                "decision { if (ball.distance > 800)",
                "decision { else if (ball.distance > 800)",
            ),
        ),
    ),
    Code(
        "XABSL0205",
        "error",
        "`stay` in a common decision",
        ("`stay` is not possible in a common decision",),
        "A common decision is shared by all states, so `stay` would mean a different state in "
        "each. Name the state with `goto`.",
        _main(
            "option main {\n",
            "option main {\n  common decision {\n    if (ball.distance > 5000)\n      stay;\n  }\n",
            "decision {\n      if",
            "decision {\n      else if",
            "decision { if (ball.distance > 800)",
            "decision { else if (ball.distance > 800)",
        ),
        (("main.xabsl", "5000)\n      stay;", "5000)\n      goto watch;"),),
    ),
    Code(
        "XABSL0206",
        "error",
        "a transition to a state that does not exist",
        ("no state `{}` in option `{}`",),
        "`goto` names a state of the same option.",
        _main("goto near;", "goto neer;"),
        (("main.xabsl", "goto neer;", "goto near;"),),
    ),
    # ---- names, calls and arguments: 03xx ----------------------------------------------
    Code(
        "XABSL0301",
        "error",
        "an unknown name in an expression",
        ("no matching symbol `{}`",),
        "An expression reads a name that is no constant, symbol or (where an enumeration is "
        "expected) enumeration value. Check the spelling, and that the file declaring it is "
        "included. Enumeration values are found only where their enumeration is expected: "
        "on the right of `==` with an enumerated symbol on the left, or as an argument or "
        "value of that enumeration.",
        _main("if (ball.distance < 500)", "if (ball.distanse < 500)"),
        (("main.xabsl", "ball.distanse", "ball.distance"),),
    ),
    Code(
        "XABSL0302",
        "error",
        "an assignment to something that cannot be set",
        ("no matching symbol: no output or internal symbol `{}`",),
        "Only output and internal symbols are set in an action block. Input symbols and "
        "constants are read only, and option parameters are set by the option's caller.",
        _main("head.pan = 0;", "ball.distance = 0;"),
        (("main.xabsl", "ball.distance = 0;", "head.pan = 0;"),),
    ),
    Code(
        "XABSL0303",
        "error",
        "an option reads a parameter it does not have",
        ("no matching symbol: option `{}` has no parameter `{}`",),
        "`@name` reads a parameter of the option it is written in; declare it at the top of "
        "the option (`float @name;`).",
        _main("head.pan = 0;", "head.pan = @angle;"),
        (("main.xabsl", "option main {\n", "option main {\n  float @angle;\n"),),
    ),
    Code(
        "XABSL0304",
        "error",
        "an ambiguous name",
        ("multiple matching symbols: `{}` is {}",),
        "The name means two things here: an option and a basic behaviour, or a symbol and a "
        "constant or an enumeration value. For a call, say which with `name option(...)` or "
        "`name behavior(...)`; otherwise rename one of them.",
        {
            "walk.xabsl": "option walk {\n  initial state go {\n    action { head.pan = 0; }"
            "\n  }\n}\n",
            "agents.xabsl": BASE["agents.xabsl"].replace(
                'include "main.xabsl";', 'include "main.xabsl";\ninclude "walk.xabsl";'
            ),
        },
        (
            ("main.xabsl", "walk(speed = 100)", "walk behavior(speed = 100)"),
            ("main.xabsl", "walk(speed = 0)", "walk behavior(speed = 0)"),
            ("main.xabsl", "head.pan = 30;", "head.pan = 30; walk option();"),
        ),
    ),
    Code(
        "XABSL0305",
        "error",
        "a call of an option or basic behaviour that does not exist",
        ("no option `{}`", "no basic behaviour `{}`", "no option or basic behaviour `{}`"),
        "An action block calls an option or basic behaviour that no included file declares.",
        _main("walk(speed = 100);", "wlak(speed = 100);"),
        (("main.xabsl", "wlak(", "walk("),),
    ),
    Code(
        "XABSL0306",
        "error",
        "an argument for a parameter that does not exist",
        ("`{}` has no parameter `{}`",),
        "A call or a parameterised input sets a parameter its declaration does not have. "
        "The hint lists the parameters there are.",
        _main("walk(speed = 100);", "walk(sped = 100);"),
        (("main.xabsl", "sped", "speed"),),
    ),
    Code(
        "XABSL0307",
        "error",
        "a parameter set twice",
        ("parameter `{}` is set more than once",),
        "Each parameter of a call is set at most once.",
        _main("walk(speed = 100);", "walk(speed = 100, speed = 50);"),
        (("main.xabsl", ", speed = 50", ""),),
    ),
    Code(
        "XABSL0308",
        "error",
        "arguments for a name that takes none",
        ("`{}` takes no arguments", "parameter `{}` takes no arguments"),
        "Only input symbols declared with parameters take arguments in an expression; "
        "constants, other symbols, enumeration values and option parameters are written "
        "without parentheses.",
        _main("head.pan = 0;", "head.pan = head.pan(x = 1);"),
        (("main.xabsl", "head.pan(x = 1)", "0"),),
    ),
    # ---- types: 04xx ---------------------------------------------------------------------
    Code(
        "XABSL0401",
        "error",
        "a value of the wrong type",
        ("wrong type: expected {}, found {}",),
        "Decimal, boolean and enumerated values do not mix: conditions are boolean, "
        "arithmetic is decimal, and a symbol or parameter takes values of its own type.",
        _main("if (ball.distance < 500)", "if (ball.distance)"),
        (("main.xabsl", "if (ball.distance)", "if (ball.distance < 500)"),),
    ),
    Code(
        "XABSL0402",
        "error",
        "a value of another enumeration",
        ("mismatching enumeration: expected a value of `{}`, found one of `{}`",),
        "An enumerated symbol or parameter takes only values of its own enumeration.",
        {
            **_symbols(
                "  enum colour { red, blue };\n  enum mood { calm, eager };\n"
                "  enum colour output led.colour;\n  enum mood input robot.mood;\n"
            ),
            **_main("head.pan = 0;", "head.pan = 0; led.colour = robot.mood;"),
        },
        (
            (
                "main.xabsl",
                "led.colour = robot.mood;",
                "led.colour = robot.mood == calm ? blue : red;",
            ),
        ),
    ),
    Code(
        "XABSL0403",
        "error",
        "the branches of `? :` differ in type",
        ("the branches differ in type: {} and {}",),
        "Both branches of a conditional expression give a value of the same type.",
        _main("head.pan = 0;", "head.pan = ball.distance > 100 ? 0 : true;"),
        (("main.xabsl", "? 0 : true", "? 0 : 45"),),
    ),
    Code(
        "XABSL0404",
        "error",
        "`==` or `!=` on boolean values",
        ("type mismatch: `{}` cannot compare boolean values",),
        "Booleans are not compared with `==` or `!=` in XABSL: write `a`, `!a`, `a && b`, or "
        "`a ? b : !b` for equality.",
        {
            **_symbols("  bool input ball.seen;\n"),
            **_main("if (ball.distance < 500)", "if (ball.seen == true)"),
        },
        (("main.xabsl", "ball.seen == true", "ball.seen"),),
    ),
    Code(
        "XABSL0405",
        "error",
        "a conditional of enumeration values left of `==`",
        ("a `? :` of enumeration values cannot be the left operand of `{}`",),
        "The left operand of `==` or `!=` decides which enumeration the right one is read "
        "in; a `? :` cannot do that. Put an enumerated symbol on the left.",
        {
            **_symbols("  enum colour { red, blue };\n  enum colour input team.colour;\n"),
            **_main(
                "if (ball.distance < 500)",
                "if ((ball.distance < 500 ? team.colour : team.colour) == red)",
            ),
        },
        (
            (
                "main.xabsl",
                "(ball.distance < 500 ? team.colour : team.colour) == red",
                "team.colour == red && ball.distance < 500",
            ),
        ),
    ),
    Code(
        "XABSL0406",
        "error",
        "a number too large",
        ("number is too large",),
        "Decimal values are double precision numbers; a literal beyond about 1.8e308 cannot "
        "be represented.",
        _main("head.pan = 0;", "head.pan = " + "9" * 400 + ";"),
        (("main.xabsl", "9" * 400, "90"),),
    ),
    # ---- the activation tree: 05xx -----------------------------------------------------
    Code(
        "XABSL0501",
        "error",
        "options that call each other in a cycle",
        ("subsequent options form a cycle: {}",),
        "An option that could activate itself, directly or through others, would make an "
        "endless activation tree; the engine refuses such behaviour.",
        {
            "turn.xabsl": "option turn {\n  initial state go {\n    action { head.pan = 10; "
            "main(); }\n  }\n}\n",
            "agents.xabsl": BASE["agents.xabsl"].replace(
                'include "main.xabsl";', 'include "main.xabsl";\ninclude "turn.xabsl";'
            ),
            **_main("walk(speed = 0);", "turn();"),
        },
        (("turn.xabsl", "head.pan = 10; main();", "head.pan = 10; walk(speed = 0);"),),
    ),
    Code(
        "XABSL0502",
        "error",
        "an option or basic behaviour twice in one activation tree",
        ("{} could run twice in one activation tree: {}",),
        "One state activates the same option or basic behaviour twice, directly or through "
        "the options it calls. The engine runs each at most once per tick: call it from one "
        "place only.",
        _main("walk(speed = 100);", "walk(speed = 100); walk(speed = 50);"),
        (("main.xabsl", " walk(speed = 50);", ""),),
    ),
    Code(
        "XABSL0503",
        "error",
        "an expression or decision beyond the engine's nesting",
        ("{} is too deep: it nests {} levels, the engine reads at most {}",),
        "The engine reads expressions and decision trees of at most 200 levels (each operator, "
        "input symbol, `? :` and `if` is one; the common decision comes before each state's "
        "own tree). Split a deep expression over internal symbols, or a deep decision over "
        "more states.",
        _main("head.pan = 0;", f"head.pan = {'(ball.distance + ' * 201}0{')' * 201};"),
        (("main.xabsl", f"{'(ball.distance + ' * 201}0{')' * 201}", "0"),),
    ),
    Code(
        "XABSL0504",
        "error",
        "a capacity or synchronized count out of range",
        ("{} `{}` of state `{}` must be {} up to {}",),
        "A state's `capacity N` is how many robots of the team may be in it at once (at least "
        "1), `synchronized N` how many must enter it together; both are whole numbers up to "
        "1,000,000.",
        _main("target state near", "target state near capacity 0"),
        (("main.xabsl", "near capacity 0", "near capacity 1"),),
    ),
    Code(
        "XABSL0505",
        "error",
        "an activation tree deeper than the engine runs",
        (
            "the activation tree of agent `{}` is too large: options call one another {} deep, "
            "the engine runs at most {}",
        ),
        "Options calling options form the activation tree; the engine runs chains of at most "
        "400 options below an agent's root. Flatten the chain: let an option do the work of "
        "the ones it only passes on to.",
        *_chain(_CHAIN),
    ),
    # ---- warnings beyond the original compiler: 06xx -----------------------------------
    Code(
        "XABSL0601",
        "warning",
        "`conflict` that is always false",
        (
            "`conflict` in an option without capacity states is always false",
            "`conflict` outside a capacity state is always false (state `{}`)",
        ),
        "`conflict` tells whether more robots of the team are in a capacity state than it "
        "allows; outside such a state it never becomes true.",
        _main("if (ball.distance < 500)", "if (ball.distance < 500 && !conflict)"),
        (("main.xabsl", "initial state watch", "initial state watch capacity 1"),),
    ),
    Code(
        "XABSL0602",
        "warning",
        "an option parameter that is never read",
        ("parameter `{}` of option `{}` is never read",),
        "The option declares a parameter that none of its decisions or actions reads.",
        _main("option main {\n", 'option main {\n  float @distance "mm";\n'),
        (("main.xabsl", "ball.distance < 500", "ball.distance < @distance"),),
    ),
    Code(
        "XABSL0603",
        "warning",
        "an option that is never used",
        ("option `{}` is never used",),
        "No agent and no option calls the option, so it never runs.",
        {
            "turn.xabsl": "option turn {\n  initial state go {\n    action { walk(speed = 0); "
            "}\n  }\n}\n",
            "agents.xabsl": BASE["agents.xabsl"].replace(
                'include "main.xabsl";', 'include "main.xabsl";\ninclude "turn.xabsl";'
            ),
        },
        (("main.xabsl", "head.pan = 30; walk(speed = 0);", "head.pan = 30; turn();"),),
    ),
    Code(
        "XABSL0604",
        "warning",
        "a symbol that is never used",
        (
            "input symbol `{}` is never used",
            "output symbol `{}` is never used",
            "internal symbol `{}` is never used",
        ),
        "No option reads or sets the symbol. Remove it, or use it.",
        _symbols("  bool input ball.seen;\n"),
        (("main.xabsl", "if (ball.distance < 500)", "if (ball.distance < 500 && ball.seen)"),),
    ),
    Code(
        "XABSL0605",
        "warning",
        "a constant that is never used",
        ("constant `{}` is never used",),
        "No option reads the constant.",
        _symbols('  const near = 500 "mm";\n'),
        (("main.xabsl", "ball.distance < 500", "ball.distance < near"),),
    ),
    Code(
        "XABSL0606",
        "warning",
        "a state that can never be reached",
        ("state `{}` of option `{}` can never be reached",),
        "No chain of transitions leads from the initial state to this state, so the option "
        "never enters it.",
        _main(
            "  }\n}\n",
            "  }\n  state lost {\n    decision { if (ball.distance < 500) goto watch; else stay; }"
            "\n    action { head.pan = 0; walk(speed = 0); }\n  }\n}\n",
        ),
        (("main.xabsl", "800) goto watch;", "800) goto lost;"),),
    ),
    Code(
        "XABSL0607",
        "warning",
        "a state that can never be left",
        ("state `{}` of option `{}` can never be left",),
        "Every branch of the state's decision stays in it, and it is not a target state: the "
        "option would remain there until a caller leaves it. Add a transition out, or mark it "
        "`target state` if staying is its purpose.",
        _main(
            "target state near {\n    decision { if (ball.distance > 800) goto watch; else stay; }",
            "state near {\n    decision { stay; }",
        ),
        (("main.xabsl", "state near", "target state near"),),
    ),
)

BY_CODE: dict[str, Code] = {c.code: c for c in CODES}


@cache
def _matcher() -> tuple[re.Pattern[str], list[str]]:
    """One regular expression with a group per message template, and each group's code."""
    parts: list[str] = []
    owners: list[str] = []
    for entry in CODES:
        for template in entry.messages:
            pattern = ".+?".join(re.escape(piece) for piece in template.split("{}"))
            parts.append(f"({pattern})")
            owners.append(entry.code)
    return re.compile("|".join(parts), re.DOTALL), owners


def code_of(message: str) -> str | None:
    """The code of a diagnostic's message, or None for a message the table does not know."""
    pattern, owners = _matcher()
    found = pattern.fullmatch(message)
    if found is None:
        return None
    assert found.lastindex is not None
    return owners[found.lastindex - 1]


def explain(code: str) -> str:
    """The text of ``xabslc --explain CODE``: the explanation, the example and its fix."""
    entry = BY_CODE[code]
    fault, fixed = entry.fault_files(), entry.fixed_files()
    lines = [f"{entry.code} ({entry.severity}): {entry.title}", "", *_wrap(entry.explanation)]
    lines.append("")
    lines.append(f"Messages: {'; '.join(m.replace('{}', '...') for m in entry.messages)}")
    changed = entry.changed_files()
    shown, more = changed[:_SHOWN], len(changed) - _SHOWN
    for title, files in (("Example", fault), ("Fixed", fixed)):
        if more > 0:
            lines += ["", f"{title}: {len(changed)} files changed; the first {_SHOWN}:"]
        for name in shown:
            if name in files:
                lines += ["", f"{title} ({name}):", *_indented(files[name])]
            else:
                lines += ["", f"{title}: without {name}"]
    others = [n for n in BASE if n not in changed]
    if others:
        lines += ["", "The example's other files:"]
        for name in others:
            lines += ["", f"{name}:", *_indented(BASE[name])]
    return "\n".join(lines)


_SHOWN = 6  # files of an example shown in full


_LINES = 30  # lines of a file shown in full


def _indented(text: str) -> list[str]:
    lines = text.splitlines()
    shown = [line if len(line) <= 120 else line[:117] + "..." for line in lines[:_LINES]]
    if len(lines) > _LINES:
        shown.append(f"... ({len(lines) - _LINES} more lines like these)")
    return ["    " + line if line else "" for line in shown]


def _wrap(text: str, width: int = 96) -> list[str]:
    import textwrap

    return textwrap.wrap(text, width)
