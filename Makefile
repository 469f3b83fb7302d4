# glidecli: every target creates the virtual environment it needs (.venv) on a fresh machine.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= out

MC_SAMPLES ?= 2000

# The suite's pytest, with Python's bytecode cache allowed (in .venv and the checkout's
# __pycache__ folders, which git ignores): the set-up installs with --no-compile, so where
# PYTHONDONTWRITEBYTECODE is set (sandboxes and CI images often set it) each of the hundreds
# of processes the suite starts compiled numpy, scipy and matplotlib again (~25 CPU-s of make test).
PYTEST := env -u PYTHONDONTWRITEBYTECODE $(BIN)/python -m pytest

.PHONY: all-figures test test-fast test-baseline-cpu test-sdist fuzz lint docs docs-html docs-test golden snapshot bench report verify claims gallery clean

$(STAMP): pyproject.toml
	@echo "glidecli: setting up $(VENV) (first run, or pyproject.toml changed): 1-3 minutes"
	@echo "glidecli: [1/3] creating the virtual environment $(VENV)"
	$(PYTHON) -m venv --without-pip $(VENV)
	@echo "glidecli: [2/3] putting a current pip (26 or newer) into it"
	@# (pip 26 resolves the ~80 packages in half the CPU time of the pip that Python 3.11 bundles:
	@# 10 against 21 CPU-s here; the Python's own pip installs it, 2 CPU-s, where ensurepip's copy
	@# and an upgrade cost 6; a Python whose pip cannot (no pip, or one older than 22.3, which
	@# lacks --python) gets ensurepip's, upgraded)
	$(PYTHON) -m pip --python $(BIN)/python install --quiet --disable-pip-version-check 'pip>=26' 2>/dev/null \
	  || { $(BIN)/python -m ensurepip --default-pip >/dev/null \
	       && $(BIN)/python -m pip install --quiet --disable-pip-version-check --upgrade pip; }
	@echo "glidecli: [3/3] installing glidecli with numpy, scipy, matplotlib, click, PyYAML, pypdf and the test tools (pip's progress follows)"
	@# (the linters are make lint's own: $(LINT_STAMP))
	@# --no-compile: Python compiles a module when it is first imported, not every file of ~40 packages
	@# up front (that was two thirds of the install's CPU time)
	$(BIN)/python -m pip install --progress-bar on --disable-pip-version-check --no-compile -e '.[test]'
	@touch $(STAMP)
	@echo "glidecli: installed; run it as $(BIN)/glidecli (or 'source $(BIN)/activate', then glidecli)"

all-figures: $(STAMP)          ## every figure of the spec: $(OUT)/figNN.png + figNN.csv (only what changed)
	$(BIN)/glidecli all --out $(OUT)

test: $(STAMP)                 ## the whole test suite (the site's build is make docs-test's)
	$(PYTEST) -q -m "not docs"

fuzz: $(STAMP)                 ## the fuzzers with four times the examples of make test (CI runs it)
	GLIDECLI_FUZZ=4 $(PYTEST) -q -m fuzz

test-fast: $(STAMP)            ## the edit-run loop: everything but the slow tests (under a CPU-minute)
	$(PYTEST) -q -m "not slow"

test-baseline-cpu: $(STAMP)    ## test-fast again with numpy's SIMD dispatch limited to its baseline (CI runs it)
	NPY_DISABLE_CPU_FEATURES="$$($(BIN)/python scripts/numpy_dispatch.py)" \
	  $(PYTEST) -q -m "not slow"

SDIST := build/sdist
test-sdist: $(STAMP)           ## the source archive's own tests: unpacked, installed in a venv of its own (CI runs it)
	rm -rf $(SDIST) && mkdir -p $(SDIST)
	$(BIN)/python -c "from setuptools import build_meta; build_meta.build_sdist('$(SDIST)')" >/dev/null
	tar -xzf $(SDIST)/glidecli-*.tar.gz -C $(SDIST)
	$(PYTHON) -m venv $(SDIST)/venv
	$(SDIST)/venv/bin/python -m pip install --quiet --no-compile "$$(echo $(SDIST)/glidecli-*/)[test]"
	cd $(SDIST)/glidecli-*/ && ../venv/bin/pytest -q -m "not slow" -p no:cacheprovider

LINT_STAMP := $(VENV)/.lint-installed
$(LINT_STAMP): $(STAMP)
	@echo "glidecli: installing the linters (ruff, mypy, check-jsonschema, zizmor)"
	$(BIN)/python -m pip install --progress-bar on --no-compile -e '.[lint]'
	@touch $(LINT_STAMP)

lint: $(LINT_STAMP)            ## ruff, mypy; the CI workflow and CITATION.cff against their schemas
	$(BIN)/ruff check .
	$(BIN)/mypy
	$(BIN)/check-jsonschema --builtin-schema vendor.github-workflows .github/workflows/*.yml
	$(BIN)/check-jsonschema --builtin-schema custom.github-workflows-require-timeout .github/workflows/*.yml
	$(BIN)/check-jsonschema --builtin-schema vendor.citation-file-format CITATION.cff
	$(BIN)/zizmor --offline --quiet .github/workflows

docs: $(STAMP)                 ## regenerate docs/CSV.md from the column declarations
	$(BIN)/python scripts/make_docs.py

DOCS_STAMP := $(VENV)/.docs-installed
$(DOCS_STAMP): $(STAMP)
	@echo "glidecli: installing the documentation tools (Sphinx, MyST-NB and an IPython kernel, the PyData theme, numpydoc, sphinx-click)"
	$(BIN)/python -m pip install --progress-bar on --no-compile -e '.[docs]'
	@touch $(DOCS_STAMP)

docs-html: $(DOCS_STAMP)       ## the documentation site in docs/_build/html (warnings are errors)
	$(BIN)/python scripts/make_site.py
	$(BIN)/sphinx-build -T -W --keep-going -q -b html docs/site docs/_build/html
	$(BIN)/python scripts/check_site_links.py docs/_build/html
	@echo "glidecli: the site is docs/_build/html/index.html"

docs-test: $(DOCS_STAMP)       ## the site's own tests (a reduced site built in a temporary folder)
	$(BIN)/python -m pytest -q -m docs tests/test_docs_site.py

gallery: $(STAMP)              ## README thumbnails in docs/gallery
	$(BIN)/python scripts/make_gallery.py

golden: $(STAMP)               ## regenerate tests/golden (deliberately!)
	$(BIN)/python scripts/make_golden.py

snapshot: $(STAMP)             ## regenerate tests/snapshot, the outputs beside the CSVs (deliberately!)
	GLIDECLI_SNAPSHOT=write $(BIN)/python -m pytest -q -p no:cacheprovider tests/test_snapshot.py

bench: $(STAMP)                ## performance table (whole processes); montecarlo samples/s
	$(BIN)/python scripts/bench.py
	$(BIN)/python scripts/bench_montecarlo.py --samples $(MC_SAMPLES)

verify: $(STAMP)
	$(BIN)/glidecli verify --out $(OUT)

claims: $(STAMP)
	$(BIN)/glidecli claims

report: $(STAMP)               ## $(OUT)/report.html and $(OUT)/report.pdf
	$(BIN)/glidecli report --out $(OUT)

clean:
	rm -rf $(VENV) build *.egg-info docs/_build docs/site/gallery
	find $(OUT) -mindepth 1 ! -name .gitkeep -delete
