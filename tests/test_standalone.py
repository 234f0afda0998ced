"""The repository stands alone (issue 21.5): no tracked page, caption, docstring, comment, configuration or workflow
file names a document outside it.

A reader has only the repository. The project's working notes (the data sheets on the literature, glass breakage,
flights and field records, the restatement of the paper's model, the design and practice notes) and the folders
they live in are not part of it: a fact they gave is cited by its original source and by ``docs/sources.md``.

Refused, case-insensitively, in the files below: the sheets by name (``literature.md``, ``field-records.md``,
``spec/model.md``, ``workflow-practice.md``, ``design-review.md``; ``breakage.md`` and ``flight.md`` unless they are
the repository's own pages, i.e. preceded by ``docs/user-guide/`` or ``user-guide/``, a path from the repository
root to a tracked file such as ``benchmarks/records/breakage.md``, or a Markdown link target resolving to a tracked
file beside the page); the model restatement by its sections (``spec section``, ``spec 2.2``, ``model spec``,
``the spec's``); and the folders ``../shared``, ``shared/docs``, ``shared/spec``, ``shared/seeds``, ``shared/data``.

Checked: ``README.md``, ``Snakefile``, ``Makefile``, ``pyproject.toml``, every page and example under ``docs/``
(not ``docs/_build``, ``docs/generated``, ``docs/auto_examples``), everything under ``src/``, ``config/``,
``workflow/``, ``profiles/`` and ``.test/``, and ``benchmarks/*.py`` (not ``benchmarks/records/``, the historical
records). ``tests/`` is not checked.
"""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import PurePosixPath

from conftest import REPO

#: Whole top-level files checked.
TOP_FILES = {"README.md", "Snakefile", "Makefile", "pyproject.toml"}
#: Folders checked recursively.
FOLDERS = ("docs/", "src/", "config/", "workflow/", "profiles/", ".test/")
#: Never checked: generated or historical, or not the project's text.
EXCLUDED = ("docs/_build/", "docs/generated/", "docs/auto_examples/", "benchmarks/records/", "tests/", ".venv/")
#: Binary or data files that carry no prose.
BINARY_SUFFIXES = {".png", ".svg", ".jpg", ".jpeg", ".gif", ".ico", ".parquet", ".pdf", ".gz", ".zip", ".woff",
                   ".woff2", ".ttf"}

#: Names and folders that exist only outside the repository.
OUTSIDE = re.compile(
    r"literature\.md|field-records\.md|spec/model\.md|workflow-practice\.md|design-review\.md"
    r"|\.\./shared\b|\bshared/(?:docs|spec|seeds|data)\b"
    r"|\bspec\s+(?:sections?\b|\d+(?:\.\d+)?\b)|\bmodel\s+spec\b|\bthe\s+spec's|\bof\s+the\s+spec\b",
    re.IGNORECASE)
#: The sheets that share a name with one of the repository's pages: the whole path-like token before it.
SHARED_NAME = re.compile(r"[\w./-]*\b(?:breakage|flight)\.md\b", re.IGNORECASE)


def tracked_files() -> list[str]:
    """The repository's files (``git ls-files``: tracked, and new ones not ignored), or every file under the root
    without git."""
    try:
        command = ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"]
        out = subprocess.run(command, cwd=REPO, capture_output=True, check=True).stdout
        files = [name for name in out.decode().split("\0") if name]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for folder, dirs, names in os.walk(REPO):
        dirs[:] = [d for d in dirs if d not in {".git", ".venv", "__pycache__", ".snakemake"}]
        files += [os.path.relpath(os.path.join(folder, n), REPO).replace(os.sep, "/") for n in names]
    return files


def checked(name: str) -> bool:
    """Whether a repository file is one of the kinds the rule covers."""
    if name.startswith(EXCLUDED) or PurePosixPath(name).suffix.lower() in BINARY_SUFFIXES:
        return False
    if name in TOP_FILES or name.startswith(FOLDERS):
        return True
    return name.startswith("benchmarks/") and name.count("/") == 1 and name.endswith(".py")


def own_page(token: str, line: str, start: int, name: str, tracked: set[str]) -> bool:
    """Whether a ``breakage.md`` or ``flight.md`` token names one of the repository's own files."""
    lowered = token.lower()
    if lowered.startswith(("docs/user-guide/", "user-guide/", "../user-guide/", "./user-guide/")):
        return True
    if "/" in token and token.lstrip("./") in tracked:
        return True  # a path from the repository root, e.g. benchmarks/records/breakage.md
    if line[max(0, start - 2):start] == "](":  # a Markdown link target, relative to the page
        target = os.path.normpath(os.path.join(os.path.dirname(name), token)).replace(os.sep, "/")
        return target in tracked
    return False


def offences(name: str, text: str, tracked: set[str]) -> list[str]:
    """``file:line: what: the line`` for every outside reference in one file's text."""
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        hits = [m.group(0) for m in OUTSIDE.finditer(line)]
        hits += [m.group(0) for m in SHARED_NAME.finditer(line)
                 if not own_page(m.group(0), line, m.start(), name, tracked)]
        found += [f"{name}:{number}: {hit!r}: {line.strip()[:120]}" for hit in hits]
    return found


def test_the_rule_reaches_the_files():
    files = [n for n in tracked_files() if checked(n)]
    for expected in ("README.md", "Snakefile", "Makefile", "docs/sources.md", "docs/user-guide/breakage.md",
                     "src/boomrisk/physics/glass.py", "src/boomrisk/schemas/scenario.schema.json",
                     "config/README.md", "config/scenarios/okc-1964.yaml", "workflow/rules/breakage.smk",
                     "workflow/report/fragility.rst", "benchmarks/bench_rare.py"):
        assert expected in files, expected
    assert not [n for n in files if n.startswith(("tests/", "benchmarks/records/"))]


def test_the_rule_tells_the_repositorys_pages_from_the_sheets():
    tracked = {"docs/user-guide/breakage.md", "docs/user-guide/flights.md", "benchmarks/records/breakage.md"}
    fine = ["see docs/user-guide/breakage.md", "[Breakage](user-guide/breakage.md)", "[risk](breakage.md) says",
            "record `benchmarks/records/breakage.md`", "[flights](docs/user-guide/flights.md)",
            "a parameter's spec", "spec : dict", "spec.get('dist')", "docs/sources.md, Glass strength"]
    bad = ["(breakage.md 2.2)", "flight.md section 4", "shared/docs/flight.md", "``../shared/spec/model.md``",
           "literature.md 1.3", "field-records.md", "spec section 6", "Spec section 7", "(spec 2.2)", "spec 7",
           "spec sections 2-4", "boomrisk model spec", "the spec's p0", "the signature of the spec (2.1",
           "shared/seeds/x.txt", "shared/data/carlson", "design-review.md", "workflow-practice.md",
           "of breakage.md 3"]
    for line in fine:
        assert offences("docs/user-guide/precision.md", line, tracked) == [], line
    for line in bad:
        assert offences("docs/user-guide/precision.md", line, tracked), line


def test_no_tracked_file_names_a_document_outside_the_repository():
    files = tracked_files()
    tracked = set(files)
    found = []
    for name in files:
        if not checked(name):
            continue
        path = REPO / name
        if not path.is_file():
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        found += offences(name, text, tracked)
    assert not found, (f"{len(found)} references to documents outside the repository (cite the original source and "
                       "docs/sources.md instead):\n" + "\n".join(found))
