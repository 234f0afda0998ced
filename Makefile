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

run: install
	$(BIN)/boomrisk spectrum --s 2.2 --r 0.5 --u 0.2 --damping 0.02 --nu-max 3 -o results/demo/spectrum.csv --plot results/demo/spectrum.png

test: install
	$(BIN)/python -m pytest

bench: install
	$(BIN)/python benchmarks/bench_solver.py

clean:
	rm -rf results/*/ .snakemake
