"""The project's one C module; every other setting is in pyproject.toml.

``perception.geometric._percept_glue`` (perception/geometric/percept_glue.c) runs the
geometric camera's steps around its kernel without bytecode (perception/geometric/glue.py
says why and what it is handed). The install needs a C compiler and Python's headers for it.
"""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension("perception.geometric._percept_glue", ["perception/geometric/percept_glue.c"])
    ]
)
