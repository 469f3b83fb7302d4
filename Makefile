# glidecli: every target creates the virtual environment it needs (.venv) on a fresh machine.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= out

.PHONY: all-figures test test-fast lint docs golden bench report verify claims gallery clean

$(STAMP): pyproject.toml
	@echo "glidecli: first run: creating $(VENV) and installing glidecli with numpy, scipy, matplotlib (about a minute)..."
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet --progress-bar off -e '.[test]'
	@touch $(STAMP)
	@echo "glidecli: installed; run it as $(BIN)/glidecli (or 'source $(BIN)/activate', then glidecli)"

all-figures: $(STAMP)          ## every figure of the spec: $(OUT)/figNN.png + figNN.csv (only what changed)
	$(BIN)/glidecli all --out $(OUT)

test: $(STAMP)                 ## the whole test suite
	$(BIN)/python -m pytest -q

test-fast: $(STAMP)            ## the edit-run loop: everything but the slow tests (under a CPU-minute)
	$(BIN)/python -m pytest -q -m "not slow"

lint: $(STAMP)                 ## ruff (pycodestyle, pyflakes, isort, bugbear)
	$(BIN)/ruff check .

docs: $(STAMP)                 ## regenerate docs/CSV.md from the column declarations
	$(BIN)/python scripts/make_docs.py

gallery: $(STAMP)              ## README thumbnails in docs/gallery
	$(BIN)/python scripts/make_gallery.py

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
