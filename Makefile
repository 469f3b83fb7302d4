# glidecli: every target creates the virtual environment it needs (.venv) on a fresh machine.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= out

.PHONY: all-figures test golden bench report verify claims clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

all-figures: $(STAMP)          ## every figure of the spec: $(OUT)/figNN.png + figNN.csv
	$(BIN)/glidecli all --out $(OUT)

test: $(STAMP)                 ## the test suite
	$(BIN)/python -m pytest -q

golden: $(STAMP)               ## regenerate tests/golden (deliberately!)
	$(BIN)/python scripts/make_golden.py

bench: $(STAMP)                ## performance table (whole processes)
	$(BIN)/python scripts/bench.py

verify: $(STAMP)
	$(BIN)/glidecli verify --out $(OUT)

claims: $(STAMP)
	$(BIN)/glidecli claims

report: $(STAMP)               ## $(OUT)/report.html and $(OUT)/report.pdf
	$(BIN)/glidecli report --out $(OUT)

clean:
	rm -rf $(VENV) build *.egg-info
	find $(OUT) -mindepth 1 ! -name .gitkeep -delete
