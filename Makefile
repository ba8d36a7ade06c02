# postint: the commands of CONTRACT.md. Each target sets up .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: derive test report bench mutate clean-venv

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test,report,bench]'
	touch $(STAMP)

derive: $(STAMP)
	$(BIN)/python -m derivations.derive $(if $(METHOD),--method $(METHOD)) $(if $(FORCE),--force)

test: $(STAMP)
	$(BIN)/python -m pytest -q $(PYTEST_ARGS)

report: $(STAMP) derive
	$(BIN)/python -m postint.report $(if $(SCENE),--scene $(SCENE)) $(if $(FORCE),--force)

bench: $(STAMP)
	$(BIN)/python -m postint.bench $(BENCH)

# deliberate bugs in a copy of the tree; reports which ones the suite misses (slow: one suite run each)
mutate: $(STAMP)
	$(BIN)/python tests/mutations.py $(if $(MUTATION),--only $(MUTATION))

clean-venv:
	rm -rf $(VENV)
