# postint: the commands documented in docs/interface.md. Each target sets up .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: derive test lint report bench design mutate clean-venv

# pip's own output goes to $(VENV)/pip.log (shown only if it fails), so that the set-up
# says in one line what it does and the test or report output follows undisturbed
PIP := $(BIN)/python -m pip install -q --disable-pip-version-check --progress-bar off

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || { echo "make: creating the virtual environment $(VENV) with $(PYTHON)"; \
		$(PYTHON) -m venv $(VENV); }
	@echo "make: installing into $(VENV): postint and postint_kernels (editable) with the dependencies of"
	@echo "      pyproject.toml and its extras test, report, bench, design (numpy, SymPy, mpmath, scipy, matplotlib,"
	@echo "      pytest, ...); about a minute the first time, log in $(VENV)/pip.log"
	@{ $(PIP) --upgrade pip && $(PIP) -e '.[test,report,bench,design]'; } > $(VENV)/pip.log 2>&1 \
		|| { cat $(VENV)/pip.log; echo "make: pip failed (log above, also in $(VENV)/pip.log)"; exit 1; }
	@touch $(STAMP)
	@echo "make: $(VENV) is ready ($(BIN)/python imports postint and postint_kernels)"

derive: $(STAMP)
	$(BIN)/python -m derivations.derive $(if $(METHOD),--method $(METHOD)) $(if $(FORCE),--force) $(if $(VERBOSE),--verbose)

# the suite runs on every core (pytest-xdist; JOBS=1 runs it in one process, in order)
JOBS ?= auto
test: $(STAMP)
	$(BIN)/python -m pytest -q -n $(JOBS) $(PYTEST_ARGS)

# ruff with the rules of pyproject.toml [tool.ruff]; FIX=1 applies ruff's safe fixes
lint: $(STAMP)
	$(BIN)/ruff check $(if $(FIX),--fix) .

# a report re-derives only what is stale (never forced: FORCE=1 re-runs the scenes, not the derivation)
report: $(STAMP)
	$(BIN)/python -m derivations.derive $(if $(VERBOSE),--verbose)
	$(BIN)/python -m postint.report $(if $(SCENE),--scene $(SCENE)) $(if $(FORCE),--force) $(if $(REFERENCE),--reference)

design: $(STAMP)
	$(BIN)/python -m postint.design.sweep $(if $(SCHEDULER),--scheduler $(SCHEDULER)) $(if $(FORCE),--force)

bench: $(STAMP)
	$(BIN)/python -m postint.bench $(BENCH)

# deliberate bugs in a copy of the tree; reports which ones the suite misses (slow: one suite run each)
mutate: $(STAMP)
	$(BIN)/python tests/support/mutations.py $(if $(MUTATION),--only $(MUTATION))

clean-venv:
	rm -rf $(VENV)
