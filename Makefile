# boomrisk: the two commands a newcomer needs are `make run` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
CORES ?= 2
SCENARIO ?=
# -W: Snakemake 9.27 prints an internal "coroutine never awaited" RuntimeWarning while writing the
# report; the filter applies to its own process only, not to the jobs.
SMK := PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/python -W "ignore:coroutine:RuntimeWarning" -m snakemake

.PHONY: install run test bench docs paper unlock clean

install: $(STAMP)

# After the editable install the solver is compiled once into numba's cache (beside the
# sources, where every job finds it), so that the first run does not pay the compile.
$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --disable-pip-version-check --quiet -c constraints.txt -e ".[test]"
	$(BIN)/python -c "import boomrisk, boomrisk.study._binning as b; boomrisk.dmf(0.5, delay=1.0, u=0.1, r=0.1); boomrisk.dmf(0.5, extremes=True); b.bin_counts([0.5], [True], [0.0, 1.0])"
	touch $(STAMP)

# SCENARIO=path/to/file.yaml runs that scenario instead of those in config/config.yaml, and
# writes its report to results/<name>/report.html (the main report is left alone).
SMK_CONFIG := $(if $(SCENARIO),--config 'scenarios=["$(SCENARIO)"]' paper=False)

run: install
	@report=results/report.html; \
	if [ -n "$(SCENARIO)" ]; then \
	  name=$$($(BIN)/boomrisk validate --name-only "$(SCENARIO)") || exit 2; \
	  report=results/$$name/report.html; \
	fi; \
	$(SMK) --cores $(CORES) $(SMK_CONFIG) --report $$report --report-after-run \
	  || { echo "make run failed: see the log named above. If an earlier run was killed, 'make unlock' first."; exit 1; }; \
	echo "results: results/<scenario>/{summary.json,tables,figures}, results/paper, report: $$report"

test: install
	$(BIN)/python -m pytest

# The benchmarks also need the bench extra (OpenTURNS, the rare-event alternatives).
bench: install
	$(BIN)/python -m pip install --disable-pip-version-check --quiet -c constraints.txt -e ".[test,bench]"
	$(BIN)/python benchmarks/bench_solver.py
	$(BIN)/python benchmarks/bench_pipeline.py
	$(BIN)/python benchmarks/bench_breakage.py
	$(BIN)/python benchmarks/bench_rare.py
	$(BIN)/python benchmarks/bench_flight.py
	$(BIN)/python benchmarks/coverage.py

# After a hard kill Snakemake keeps its lock; this removes it (only when no run is going on).
unlock: install
	$(SMK) --unlock $(SMK_CONFIG)

clean:
	rm -rf results/*/ .snakemake

# The documentation site: Sphinx (pydata theme, numpydoc, sphinx-gallery, executed examples), warnings as
# errors, no network. Into docs/_build/html.
docs: install
	$(BIN)/python -m pip install --disable-pip-version-check --quiet -c constraints.txt -e ".[test,docs]"
	$(BIN)/python -m sphinx -W --keep-going -b html -j 1 docs docs/_build/html
	@echo "docs: docs/_build/html/index.html"
