"""The package's layer cake: io and validation at the bottom, then physics, study, report, the CLI on top. No module
imports one of a layer above its own (at the top of the file or inside a function), and the imports between
modules form no cycle; no module under study/ is longer than 450 lines (issue 19)."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "boomrisk"

#: Each module's layer, by its first name under boomrisk (the package's __init__ re-exports the public API and
#: _warmup runs tiny studies at install: both sit above the study layer).
LAYERS = {"io": 0, "_validation": 0, "layout": 0, "constants": 0, "api": 4, "physics": 1, "study": 2, "calibration": 2,
          "report": 3, "cli": 4, "__init__": 4,
          "_warmup": 4, "__main__": 4}


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        name = ".".join(("boomrisk",) + (parts[:-1] if parts[-1] == "__init__" else parts))
        out[name] = path
    return out


def _imports(path: Path, name: str, modules) -> set[str]:
    """The package's modules that ``path`` imports, anywhere in the file."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1] + ([base] if base else []))
            targets = [base] + [f"{base}.{alias.name}" for alias in node.names]
        else:
            continue
        found |= {t for t in targets if t in modules and t != name}
    return found


def _layer(name: str) -> int:
    parts = name.split(".")
    return LAYERS[parts[1] if len(parts) > 1 else "__init__"]


def test_no_import_runs_up_a_layer():
    modules = _modules()
    upward = [f"{name} imports {target}" for name, path in modules.items() for target in _imports(path, name, modules)
              if _layer(target) > _layer(name) and target != "boomrisk"]
    assert not upward, upward


def test_the_imports_between_modules_form_no_cycle():
    modules = _modules()
    graph = {name: {t for t in _imports(path, name, modules) if t != "boomrisk"} for name, path in modules.items()}
    state, cycles = {}, []

    def visit(node, trail):
        state[node] = "open"
        for target in sorted(graph[node]):
            if state.get(target) == "open":
                cycles.append(trail[trail.index(target):] + [target])
            elif target not in state:
                visit(target, trail + [target])
        state[node] = "done"

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not cycles, cycles


def test_every_study_module_is_at_most_450_lines():
    long = {path.name: n for path in (PACKAGE / "study").glob("*.py")
            if (n := len(path.read_text().splitlines())) > 450}
    assert not long, long
