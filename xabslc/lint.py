"""Checks beyond the original compiler."""

from __future__ import annotations

from . import model as m
from .diagnostics import Reporter


def check_activation(program: m.Program, reporter: Reporter) -> None:
    pass


def lint_program(program: m.Program, reporter: Reporter) -> None:
    pass
