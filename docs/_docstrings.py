"""The docstring rule of the physics and study layers: every public function has numpydoc ``Parameters`` (when it
takes any) and ``Returns`` (or ``Yields``) sections.

Run by the docs build (``docs/conf.py``: a missing section is a warning, and warnings are errors) and by
``tests/test_docstrings.py``; ``python docs/_docstrings.py`` lists what is missing.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil

#: The layers whose public functions the rule covers.
PACKAGES = ("boomrisk.physics", "boomrisk.study", "boomrisk.calibration")


def public_functions():
    """(module name, function name, function) of every public function defined in :data:`PACKAGES`.

    Public: named in the module's ``__all__`` (or, without one, not starting with an underscore).
    """
    import boomrisk

    for info in pkgutil.walk_packages(boomrisk.__path__, "boomrisk."):
        if not info.name.startswith(PACKAGES):
            continue
        module = importlib.import_module(info.name)
        names = getattr(module, "__all__", None) or [n for n in vars(module) if not n.startswith("_")]
        for name in names:
            obj = getattr(module, name, None)
            obj = getattr(obj, "py_func", obj)  # a compiled kernel: its Python function
            if inspect.isfunction(obj) and obj.__module__ == info.name:
                yield info.name, name, obj


def sections(docstring: str | None) -> set[str]:
    """The numpydoc section headers of a docstring (a title line underlined by dashes of its length), with no
    dependency on numpydoc itself (the test extra does not install the docs tools)."""
    lines = inspect.cleandoc(docstring or "").splitlines()
    return {title.strip() for title, rule in zip(lines, lines[1:])
            if title.strip() and set(rule.strip()) == {"-"} and len(rule.strip()) == len(title.strip())}


def missing_sections() -> list[str]:
    """``module.function: missing Parameters, Returns`` for each public function that lacks a section."""
    out = []
    for module, name, function in public_functions():
        found = sections(function.__doc__)
        lacks = []
        if any(p not in ("self", "cls") for p in inspect.signature(function).parameters) and "Parameters" not in found:
            lacks.append("Parameters")
        if not found & {"Returns", "Yields"}:
            lacks.append("Returns")
        if lacks:
            out.append(f"{module}.{name}: missing {', '.join(lacks)}")
    return out


if __name__ == "__main__":
    found = missing_sections()
    print("\n".join(found) or "every public function of physics/ and study/ has its sections")
    print(f"{len(found)} missing")
