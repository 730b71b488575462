"""The project's one C module; every other setting is in pyproject.toml.

``perception.geometric._percept_glue`` (perception/geometric/percept_glue.c) runs the
geometric camera's steps around its kernel without bytecode. It is optional: without a C
compiler the install goes on and ``perception.geometric`` runs the same steps in Python.
"""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension(
            "perception.geometric._percept_glue",
            ["perception/geometric/percept_glue.c"],
            optional=True,
        )
    ]
)
