# make demo: create .venv if missing, install, reproduce the paper into results/.
# make test: lint, format check, type check and the test suite (slow tests included).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/rlv-takeoff reproduce --out results

test: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	$(BIN)/mypy
	$(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[test,bench]"
	$(BIN)/python benchmarks/performance_doc.py --begin
	$(BIN)/python benchmarks/bench.py
	$(BIN)/python benchmarks/kernel_bench.py
	$(BIN)/python benchmarks/campaign_bench.py
	$(BIN)/python benchmarks/open_loop_bench.py
	$(BIN)/python benchmarks/performance_doc.py --end

clean:  # also this checkout's compiled core, not other checkouts' (docs/cli.md: the compilation cache)
	-test ! -x $(BIN)/python || $(BIN)/python -c "from rlv_takeoff.core.entry import remove_caches; remove_caches()"
	rm -rf $(VENV) results .pytest_cache .hypothesis .ruff_cache .mypy_cache src/rlv_takeoff.egg-info \
		src/rlv_takeoff/core/__pycache__
