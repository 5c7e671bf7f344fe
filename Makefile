# Every target sets up what it needs: a fresh clone with Python 3.11+ and the package registries suffices.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# The real data beside the checkout when it is there, unless the caller points elsewhere.
ifneq ($(wildcard ../shared/data/foon),)
export FOONPLAN_DATA ?= $(abspath ../shared/data)
endif

.PHONY: demo test lint typecheck pytest bench clean

# The stamp is older than pyproject.toml when dependencies changed: reinstall then.
$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' || { echo "foonplan needs Python 3.11 or newer (PYTHON=$(PYTHON))"; exit 1; }
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@touch $(STAMP)

demo: $(STAMP)
	$(BIN)/foonplan demo --out demo-out

test: $(STAMP) lint typecheck pytest

lint: $(STAMP)
	$(BIN)/ruff check src tests bench

typecheck: $(STAMP)
	$(BIN)/mypy src

pytest: $(STAMP)
	$(BIN)/pytest -q

bench: $(STAMP)
	$(BIN)/python bench/load_kb.py
	$(BIN)/python bench/retrieval.py

clean:
	rm -rf $(VENV) .mypy_cache .pytest_cache .ruff_cache .hypothesis
