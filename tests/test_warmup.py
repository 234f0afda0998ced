"""The kernels compiled at install (boomrisk._warmup): every compiled entry point of the package is compiled by it."""

import importlib
import os
import pkgutil
import subprocess
import sys

import pytest
from numba.core.registry import CPUDispatcher

import boomrisk


def _entry_points():
    """(module, name, first line) of every numba kernel of the package that Python calls (not inlined ones)."""
    found = []
    for info in pkgutil.walk_packages(boomrisk.__path__, "boomrisk."):
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if isinstance(obj, CPUDispatcher) and obj.__module__ == info.name \
                    and obj.targetoptions.get("inline", "never") != "always":
                found.append((info.name, name, obj.py_func.__code__.co_firstlineno))
    return found


def test_the_package_has_compiled_kernels_to_warm():
    names = {name for _, name, _ in _entry_points()}
    assert {"_nwave_kernel", "_gfpm_break", "campaign_probabilities", "_equivalent_kernel"} <= names


@pytest.mark.slow
def test_warmup_compiles_every_kernel_into_the_cache(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"), "BOOMRISK_CACHE": str(tmp_path / "tables")}
    subprocess.run([sys.executable, "-m", "boomrisk._warmup"], check=True, env=env, capture_output=True)
    cached = {p.name for p in (tmp_path / "numba").rglob("*.nbi")}
    missing = [f"{module}.{name}" for module, name, _ in _entry_points()
               if not any(c.startswith(f"{module.rsplit('.', 1)[-1]}.{name}-") for c in cached)]
    assert not missing, f"not compiled by boomrisk._warmup: {missing}"
