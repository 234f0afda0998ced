"""Reference results: every table, shard and summary of the `.test/` studies and of one reduced breakage study
(``tests/data/reference-residential.yaml``), recomputed and compared with the digests recorded in
``tests/data/reference_results.json``.

The guard of a change that must not change results (the re-seating of ``study/``, issue 19): the recorded
digests are regenerated only by a commit that says which results changed and why::

    .venv/bin/python tests/test_reference_results.py --write

Each file has two digests: SHA-256 of its exact content (every float's bits; a JSON file's bytes), and of its
content with every float rounded to 12 significant digits. On a machine whose CPU features (numpy's SIMD
dispatch, which picks the kernels of exp, log and the like) are those of the recording machine, the exact
digests must be equal; elsewhere the last bits of a float may differ, and the rounded digests must be.
The studies run through the :class:`~boomrisk.api.Study` API in this process (the workflow's jobs call the
same functions; ``tests/test_workflow.py`` checks the two agree).
"""

from __future__ import annotations

import hashlib
import json
import platform
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

REPO = Path(__file__).resolve().parents[1]
RECORD = REPO / "tests/data/reference_results.json"
#: The studies, as paths relative to .test/ (where the workflow's test configuration runs them).
STUDIES = ("config/scenarios/tiny.yaml", "config/scenarios/tiny-spectrum.yaml", "config/scenarios/tiny-breakage.yaml",
           "config/scenarios/tiny-flight.yaml", "../tests/data/reference-residential.yaml")
SIGNIFICANT = 12


def cpu_features() -> list[str]:
    """The machine and the CPU features numpy dispatches on (the ones this CPU has)."""
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:  # another numpy layout: the machine alone
        features = {}
    return [platform.machine()] + sorted(name for name, present in features.items() if present)


def _rounded(value):
    if isinstance(value, float):
        return float(f"{value:.{SIGNIFICANT}g}")
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    return value


def _column_bytes(values: np.ndarray, rounded: bool) -> bytes:
    if values.dtype.kind == "f":
        if rounded:
            return "\n".join(f"{x:.{SIGNIFICANT}g}" for x in values.tolist()).encode()
        return np.ascontiguousarray(values).tobytes()
    if values.dtype.kind in "iub":
        return np.ascontiguousarray(values).tobytes()
    return json.dumps([None if v is None else str(v) for v in values.tolist()]).encode()


def table_digests(path) -> dict:
    """The exact and rounded digests of a Parquet file: its key-value metadata (the provenance), each column's
    name, type and values."""
    table = pq.read_table(path)
    metadata = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items() if k != b"ARROW:schema"}
    out = {}
    for kind, rounded in (("sha256", False), ("sha256_rounded", True)):
        digest = hashlib.sha256()
        parsed = {k: json.loads(v) if v[:1] in "{[" else v for k, v in metadata.items()}
        digest.update(json.dumps(_rounded(parsed) if rounded else metadata, sort_keys=True).encode())
        for name in table.column_names:
            column = table.column(name)
            digest.update(f"{name}:{column.type}".encode())
            digest.update(_column_bytes(column.to_numpy(zero_copy_only=False), rounded))
        out[kind] = digest.hexdigest()
    return out


def json_digests(path) -> dict:
    """The exact (the file's bytes) and rounded digests of a JSON file."""
    text = Path(path).read_bytes()
    rounded = json.dumps(_rounded(json.loads(text)), sort_keys=True).encode()
    return {"sha256": hashlib.sha256(text).hexdigest(), "sha256_rounded": hashlib.sha256(rounded).hexdigest()}


def compute(folder) -> dict:
    """Run the reference studies into ``folder``; the digests of every file they write, by path in it."""
    import os

    from boomrisk.api import Study

    folder = Path(folder).resolve()
    here = os.getcwd()
    os.chdir(REPO / ".test")  # the sources recorded in the provenance are these relative paths
    try:
        for path in STUDIES:
            Study.from_yaml(path).run(folder=folder, progress=False, figures=False)
    finally:
        os.chdir(here)
    digests = {}
    for file in sorted(folder.rglob("*")):
        if file.suffix == ".parquet":
            digests[file.relative_to(folder).as_posix()] = table_digests(file)
        elif file.suffix == ".json":
            digests[file.relative_to(folder).as_posix()] = json_digests(file)
    return digests


@pytest.mark.slow
def test_results_equal_the_recorded_reference(tmp_path):
    record = json.loads(RECORD.read_text())
    digests = compute(tmp_path)
    assert sorted(digests) == sorted(record["files"]), "the studies write other files than recorded"
    kind = "sha256" if cpu_features() == record["cpu_features"] else "sha256_rounded"
    changed = [name for name, d in digests.items() if d[kind] != record["files"][name][kind]]
    assert not changed, f"results differ from the reference ({kind}): {changed}"


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python tests/test_reference_results.py --write  (records the current results)")
    import tempfile

    with tempfile.TemporaryDirectory() as scratch:
        files = compute(scratch)
    RECORD.write_text(json.dumps({"cpu_features": cpu_features(), "significant_digits": SIGNIFICANT,
                                  "studies": list(STUDIES), "files": files}, indent=1, sort_keys=True) + "\n")
    print(f"wrote {RECORD}: {len(files)} files")
