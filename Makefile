# postint: the commands documented in docs/interface.md. Each target sets up .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: derive test report bench clean-venv

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test,report,bench]'
	touch $(STAMP)

derive: $(STAMP)
	$(BIN)/python -m derivations.derive $(if $(METHOD),--method $(METHOD)) $(if $(FORCE),--force) $(if $(VERBOSE),--verbose)

test: $(STAMP)
	$(BIN)/python -m pytest -q $(PYTEST_ARGS)

report: $(STAMP) derive
	$(BIN)/python -m postint.report $(if $(SCENE),--scene $(SCENE)) $(if $(FORCE),--force)

bench: $(STAMP)
	$(BIN)/python -m postint.bench $(BENCH)

clean-venv:
	rm -rf $(VENV)
