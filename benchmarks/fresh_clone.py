"""The newcomer's first hour, measured: `make install`, `make run` and `make test` from a fresh clone.

Each measurement starts from a new `git clone` of a revision (default: HEAD of this repository)
into a temporary folder: no `.venv`, no `results/`, no numba cache beside the sources. The
caches that would otherwise survive between clones are pointed at new empty folders for the
run: pip's (``PIP_NO_CACHE_DIR``), matplotlib's (``MPLCONFIGDIR``), the plate-table cache
(``BOOMRISK_CACHE``) and ``XDG_CACHE_HOME``. What is left is what a fresh machine has: the
package registries the machine's pip is configured with.

Two clones are measured, one after the other:

- clone A: ``make install``, then ``make run`` (the workflow of the configured scenarios);
  the README's "make run from a fresh clone" is their sum.
- clone B: ``make test`` (its own install, then the suite).

The record is appended to ``benchmarks/records/fresh_clone.md`` (and ``.json``) with the
revision, the date and the machine's core count. The machine is noisy: run it with nothing
else running, and compare revisions by running it for each in the same session
(``--rev``).

Usage: python benchmarks/fresh_clone.py [--rev REV] [--skip-test] [--keep]
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
RECORDS = REPO / "benchmarks" / "records"


def _timed(command: list[str], cwd: Path, env: dict, log: Path) -> tuple[float, int]:
    """Wall seconds and exit status of ``command`` run in ``cwd``, its output appended to ``log``."""
    start = time.perf_counter()
    with log.open("a") as out:
        out.write(f"\n$ {' '.join(command)}\n")
        out.flush()
        status = subprocess.call(command, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT)
    return time.perf_counter() - start, status


def _fresh_env(scratch: Path) -> dict:
    """The environment of a newcomer: every cache that outlives a clone pointed at an empty folder."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "BOOMRISK_", "VIRTUAL_ENV"))}
    for name in ("mpl", "xdg", "boomrisk"):
        (scratch / name).mkdir()
    env.update(
        PIP_NO_CACHE_DIR="1",
        MPLCONFIGDIR=str(scratch / "mpl"),
        XDG_CACHE_HOME=str(scratch / "xdg"),
        BOOMRISK_CACHE=str(scratch / "boomrisk"),
    )
    return env


def _clone(rev: str, into: Path) -> None:
    subprocess.run(["git", "clone", "--quiet", "--no-hardlinks", str(REPO), str(into)], check=True)
    subprocess.run(["git", "checkout", "--quiet", rev], cwd=into, check=True)


def _fresh_clone(rev: str, scratch: Path, label: str) -> tuple[Path, dict, Path]:
    """A new clone ``scratch/label`` of ``rev``, its newcomer's environment (empty caches) and its log file."""
    clone = scratch / label
    _clone(rev, clone)
    (scratch / f"{label}-caches").mkdir()
    return clone, _fresh_env(scratch / f"{label}-caches"), scratch / f"{label}.log"


def _suite_summary(log: Path) -> str:
    """The pytest summary line (``N passed ... in T s``) from the log, if there is one."""
    lines = [line for line in log.read_text().splitlines() if " passed" in line and " in " in line]
    return lines[-1].strip("= ") if lines else ""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rev", default="HEAD", help="revision to clone (default HEAD)")
    parser.add_argument("--skip-test", action="store_true", help="measure install and make run only")
    parser.add_argument("--keep", action="store_true", help="keep the clones and logs")
    args = parser.parse_args(argv)

    rev = subprocess.run(
        ["git", "rev-parse", "--short", args.rev], cwd=REPO, check=True, capture_output=True, text=True
    ).stdout.strip()
    scratch = Path(tempfile.mkdtemp(prefix="boomrisk-fresh-"))
    result: dict = {
        "revision": rev,
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "cores": os.cpu_count(),
        "python": sys.version.split()[0],
    }
    try:
        a, env, log_a = _fresh_clone(rev, scratch, "a")
        result["install_s"], status = _timed(["make", "install"], a, env, log_a)
        if status:
            raise SystemExit(f"make install failed (exit {status}); log: {log_a}")
        installed = time.time()
        result["run_s"], status = _timed(["make", "run"], a, env, log_a)
        result["run_status"] = status
        if status:
            print(f"make run failed (exit {status}); log: {log_a}")
        # numba writes a kernel's cache files when it compiles it: any written during the run was compiled by a job
        result["compiled_by_jobs"] = sorted({p.name.split("-")[0] for p in (a / "src").rglob("*.nb[ic]")
                                             if p.stat().st_mtime > installed})
        result["install_and_run_s"] = result["install_s"] + result["run_s"]
        if not args.skip_test:
            b, env, log_b = _fresh_clone(rev, scratch, "b")
            result["test_s"], status = _timed(["make", "test"], b, env, log_b)
            result["test_status"] = status
            result["suite"] = _suite_summary(log_b)
    finally:
        if args.keep:
            print(f"clones and logs kept in {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)

    lines = [
        f"### {result['revision']}, {result['date']}, {result['cores']} cores, Python {result['python']}",
        "",
        "| step (fresh clone, no caches) | wall time |",
        "|---|---:|",
        f"| `make install` | {result['install_s']:.0f} s |",
        f"| `make run` after it (the workflow) | {result['run_s']:.0f} s (exit {result['run_status']}) |",
        f"| **`make run` from a fresh clone** (install + workflow) | **{result['install_and_run_s']:.0f} s** |",
    ]
    compiled = ", ".join(result["compiled_by_jobs"]) or "none"
    if "test_s" in result:
        lines.append(f"| **`make test` from a fresh clone** (install + suite) | **{result['test_s']:.0f} s** |")
        lines.append("")
        lines.append(f"suite: {result['suite'] or 'no summary line'} (exit {result['test_status']})")
    lines += ["", f"kernels compiled by the run's jobs (not at install): {compiled}"]
    text = "\n".join(lines) + "\n"
    print(text)
    RECORDS.mkdir(parents=True, exist_ok=True)
    with (RECORDS / "fresh_clone.md").open("a") as out:
        out.write("\n" + text)
    history_path = RECORDS / "fresh_clone.json"
    history = json.loads(history_path.read_text()) if history_path.exists() else []
    history.append(result)
    history_path.write_text(json.dumps(history, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
