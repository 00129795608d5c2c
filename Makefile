# make demo: create .venv if missing, install, run the main job. make test: the test suite.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/rlv-takeoff run open-loop-takeoff --out results/open-loop-takeoff
	$(BIN)/rlv-takeoff run nesc-case-2 --out results/nesc-case-2

test: $(STAMP)
	$(BIN)/ruff check src tests
	$(BIN)/python -m pytest -q

clean:
	rm -rf $(VENV) results .pytest_cache
