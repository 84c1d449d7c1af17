# The two commands of the README: `make reproduce` and `make test`. Both create .venv and
# install only what they run: reproduce the plot extra, test the test extra (the Ray
# tests skip without Ray: `make test TEST_EXTRAS=test,ray` runs them, as .ci/run does).
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
TEST_EXTRAS ?= test
REPRODUCE_EXTRAS ?= plot
LINT_EXTRAS ?= dev
OUT ?= results
comma := ,
stamp = $(BIN)/.installed-$(subst $(comma),-,$(1))

.PHONY: test reproduce lint bench clean

# One stamp per set of extras; installing one set never removes another's packages.
$(BIN)/.installed-%: pyproject.toml
	@test -n "$(PYTHON)" || { echo "make: Python 3.11+ not found (set PYTHON=...)"; exit 1; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[$(subst -,$(comma),$*)]'
	@touch $@

test: $(call stamp,$(TEST_EXTRAS))
	@# pytest exits 5 when it collects no test: that is a failure here, never a pass.
	$(BIN)/python -m pytest; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: pytest collected no test"; exit 1; fi; exit $$rc

reproduce: $(call stamp,$(REPRODUCE_EXTRAS))
	$(BIN)/rhtn reproduce --out $(OUT)

lint: $(call stamp,$(LINT_EXTRAS))
	$(BIN)/ruff check src tests benchmarks examples
	$(BIN)/mypy
	$(BIN)/mypy examples/plugin-world/src

bench: $(call stamp,$(TEST_EXTRAS))
	$(BIN)/python benchmarks/bench_core.py

clean:
	rm -rf $(VENV) build dist src/*.egg-info .pytest_cache .ruff_cache
