# The two commands of the README.  Each creates or reuses .venv and installs what it needs.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-$(shell cat pyproject.toml | cksum | cut -d' ' -f1)
OUT    := reports/build

.PHONY: report test check venv clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	rm -f $(VENV)/.installed-*
	touch $@

venv: $(STAMP)

## make report: check every claim and write the results into reports/build/
report: $(STAMP)
	mkdir -p $(OUT)
	$(BIN)/dqverify check --json $(OUT)/results.json --junit $(OUT)/junit.xml

## make test: the test suite (unit tests, doctests, registry lint, CLI)
test: $(STAMP)
	$(BIN)/python -m pytest -p no:cacheprovider

clean:
	rm -rf $(VENV) $(OUT)
