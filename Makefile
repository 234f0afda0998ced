# boomrisk: the two commands a newcomer needs are `make run` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
CORES ?= 2
SCENARIO ?=

.PHONY: install run test bench paper clean

install: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --disable-pip-version-check --quiet -c constraints.txt -e ".[test]"
	touch $(STAMP)

# SCENARIO=path/to/file.yaml runs that scenario instead of those in config/config.yaml.
SMK_CONFIG := $(if $(SCENARIO),--config 'scenarios=["$(SCENARIO)"]' paper=False)

run: install
	PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/snakemake --cores $(CORES) $(SMK_CONFIG)
	PATH="$(CURDIR)/$(BIN):$$PATH" PYTHONWARNINGS=ignore::RuntimeWarning $(BIN)/snakemake --cores $(CORES) $(SMK_CONFIG) --report results/report.html
	@echo "results: results/<scenario>/{summary.json,tables,figures}, results/paper, report: results/report.html"

test: install
	$(BIN)/python -m pytest

bench: install
	$(BIN)/python benchmarks/bench_solver.py

clean:
	rm -rf results/*/ .snakemake
