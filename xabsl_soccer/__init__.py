"""The distribution's own small package: the ``xabsl-soccer`` command and the extras' check.

- :mod:`xabsl_soccer.extras` says which extra to install when a part's libraries are missing;
- :mod:`xabsl_soccer.cli` is the ``xabsl-soccer`` console script (match, tournament, view,
  explain, demo), which hands each command to the behaviours' command line.
"""
