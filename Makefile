# postint: the commands of CONTRACT.md. Each target sets up .venv on first use.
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
	$(BIN)/python -m derivations.derive $(if $(METHOD),--method $(METHOD)) $(if $(FORCE),--force)

test: $(STAMP)
	$(BIN)/python -m pytest -q $(PYTEST_ARGS)

report: $(STAMP) derive
	@if [ -f src/postint/report.py ] || [ -d src/postint/report ]; then \
		$(BIN)/python -m postint.report $(if $(SCENE),--scene $(SCENE)); \
	else echo "make report: not built yet (issue 5)"; fi

bench: $(STAMP)
	@if [ -f src/postint/bench.py ] || [ -d src/postint/bench ]; then \
		$(BIN)/python -m postint.bench; \
	else echo "make bench: not built yet (issues 4 and 6)"; fi

clean-venv:
	rm -rf $(VENV)
