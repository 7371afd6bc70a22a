# The two commands of the README.  Each creates or reuses .venv and installs what it needs.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-$(shell cat pyproject.toml | cksum | cut -d' ' -f1)
OUT    := reports/build

.PHONY: report test check venv clean bench bench-handeye system-deps

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,handeye,report,peers]'
	rm -f $(VENV)/.installed-*
	touch $@

venv: $(STAMP)

## Debian packages the reports and their tests need: pdflatex (texlive) and headless Chromium;
## GNU Octave for the MATLAB/Octave client of the oracle (examples/octave, tests/test_octave.py).
system-deps:
	@command -v pdflatex >/dev/null && test -x /usr/bin/chromium && command -v octave-cli >/dev/null || { \
	  if [ "$$(id -u)" = 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
	    apt-get install -y -qq --no-install-recommends chromium texlive-latex-base octave; \
	  else echo "need: sudo apt-get install --no-install-recommends chromium texlive-latex-base octave"; exit 1; fi; }

## make report: check every claim, then write results, JUnit, HTML, LaTeX and PDF into reports/build/
## (the reports are written even when a verdict differs; make still exits 1 then)
## With the peers extra, the report also grades the public implementations (a Peer implementations section).
PEER_FAMILIES := qrank-pinv,products,handeye,dq-exp-log

report: $(STAMP) system-deps
	mkdir -p $(OUT)
	$(BIN)/dqverify check --output $(OUT)/results.json --junit $(OUT)/junit.xml; status=$$?; \
	peers=; if $(BIN)/python -c 'import importlib.util as u, sys; sys.exit(not any(u.find_spec(m) for m in ("quatica", "dqrobotics", "cv2")))'; then \
	  $(BIN)/dqverify oracle export $(OUT)/corpus --families $(PEER_FAMILIES) >/dev/null && \
	  $(BIN)/dqverify oracle peers $(OUT)/corpus --json $(OUT)/peers.json --output $(OUT)/peers.md >/dev/null && \
	  peers="--peers $(OUT)/peers.json" || exit $$?; fi; \
	$(BIN)/dqverify report --results $(OUT)/results.json --output $(OUT) $$peers || exit $$?; exit $$status

## make test: the test suite (unit tests, doctests, registry lint, CLI, reports in Chromium and pdflatex)
test: $(STAMP) system-deps
	DQVERIFY_REQUIRE_OCTAVE=1 $(BIN)/python -m pytest -p no:cacheprovider

## make bench: time the AX - YB = C and AX = B, XC = D solvers and the mixed-precision refinement against their targets (bench/results.json, bench/axyb.png, bench/dqsys-results.json, bench/precision-results.json; see bench/README.md)
bench: $(STAMP)
	$(BIN)/python bench/axyb.py
	$(BIN)/python bench/dqsys.py
	$(BIN)/python bench/axyb_precision.py

## make bench-handeye: compare the hand-eye solvers with OpenCV (bench/handeye-results.json, bench/handeye.png)
bench-handeye: $(STAMP)
	$(BIN)/python bench/handeye.py

clean:
	rm -rf $(VENV) $(OUT)
