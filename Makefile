# make demo: create .venv if missing, install, reproduce the paper into results/.
# make test: lint, format check, type check and the whole test suite (slow tests included) on
#   JOBS pytest-xdist workers, both cores here; the first worker to fly compiles the core, once,
#   and the others wait for it and load it (tests/conftest.py). CI runs it (.ci/run).
# make test-fast: the edit loop: the same checks, then every test not marked slow (no whole
#   reproduce, campaign, benchmark, docs' examples) on JOBS workers, for a compiled core in
#   the cache (the first test that flies after a core edit compiles it). Their wall times:
#   docs/performance.md (benchmarks/test_suite_bench.py).
PY ?= python3
JOBS ?= 2
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

PYTEST := $(BIN)/python -m pytest -q -n $(JOBS) --dist loadgroup

.PHONY: demo lint test test-fast bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/rlv-takeoff reproduce --out results

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	$(BIN)/mypy

test: lint
	$(PYTEST)

test-fast: lint
	$(PYTEST) -m "not slow"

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
