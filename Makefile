# Suspension Design by Multi-Objective Optimization -- build, test and teach.
#   make book       build the HTML book into _build/html, the chapters' slides into
#                   _build/html/slides (creates .venv, fetches JS assets)
#   make test       run every test (unit, notebooks, exercises, strict build, headless browser)
#   make lab        JupyterLab on the course, same environment
#   make exercises  regenerate exercises/ from solutions/; derive the cells' JupyterLab and slide
#                   metadata from their tags in book/, solutions/ and exercises/
#   make test-grading  the checker's tests and the nbgrader round trip (generate, submit, autograde)
#   make bench      run the benchmarks in bench/ (installs pymoo into .venv)

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
ASSETS := book/vendor/.installed
# JupyterLab's settings for the course (quiet and offline: no news, no update check; RISE's
# white theme, which fetches no web font): installed into the venv from the tracked file
LAB_SETTINGS := $(VENV)/share/jupyter/lab/settings/overrides.d/suspension.json
# and the course's own small JupyterLab extension (a prebuilt one, no build step): the MyST
# references jupyterlab-myst cannot resolve ({cite}, {doc}) read as words
LAB_EXT_SRC := tools/jupyterlab/suspension-myst-references
LAB_EXT := $(VENV)/share/jupyter/labextensions/suspension-myst-references/package.json
LAB := $(LAB_SETTINGS) $(LAB_EXT)

.PHONY: book book-nosolutions test test-notebooks test-grading lab exercises bench venv assets clean

venv: $(STAMP) $(LAB)

$(STAMP): requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	$(BIN)/python -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (suspension)" > /dev/null
	touch $@

$(LAB_SETTINGS): tools/jupyterlab/overrides.json $(STAMP)
	mkdir -p $(dir $@)
	cp $< $@

$(LAB_EXT): $(LAB_EXT_SRC)/package.json $(LAB_EXT_SRC)/static/remoteEntry.js $(STAMP)
	rm -rf $(dir $@)
	mkdir -p $(dir $@)
	cp -r $(LAB_EXT_SRC)/. $(dir $@)

assets: $(ASSETS)

$(ASSETS): package.json package-lock.json tools/vendor_assets.py $(STAMP)
	npm ci --no-audit --no-fund --loglevel=error
	$(BIN)/python tools/vendor_assets.py node_modules book/vendor
	touch $@

# The panels' ES module is saved into each executed notebook's widget state: when it changes,
# the execution cache (keyed on the notebooks' code only) must go.
PANEL_STAMP := _build/.panels-stamp
$(PANEL_STAMP): $(wildcard src/suspension/widgets/*.js src/suspension/widgets/js/*.js src/suspension/widgets/*.css src/suspension/widgets/js/*.css) src/suspension/widgets/__init__.py src/suspension/widgets/panels.py src/suspension/widgets/run_panels.py src/suspension/drawing.py
	rm -rf _build/.jupyter_cache
	mkdir -p _build && touch $@

# The notebooks are executed first in parallel (one per CPU) into the build's execution cache.
book: $(STAMP) $(ASSETS) $(PANEL_STAMP)
	PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/python tools/execute_notebooks.py .
	PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/jupyter-book build . -W -n --keep-going
	$(BIN)/python tools/build_slides.py _build
	@echo "Book written to: $(CURDIR)/_build/html/index.html (slides in _build/html/slides/)"

# The book without the solutions part (for a lecturer publishing during term).
book-nosolutions: $(STAMP) $(ASSETS) $(PANEL_STAMP)
	rm -rf _build/html
	$(BIN)/python tools/toc_without_solutions.py _toc.yml _build/toc-nosolutions.yml _config.yml _build/config-nosolutions.yml
	PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/jupyter-book build . --toc _build/toc-nosolutions.yml --config _build/config-nosolutions.yml -W -n --keep-going
	$(BIN)/python tools/build_slides.py _build
	@echo "Book (no solutions) written to: $(CURDIR)/_build/html/index.html"

# Each notebook runs once: the strict build of tests/conftest.py (built_book) executes every
# chapter and solution, and tests/test_notebooks_executed.py checks that run cell by cell. The
# build runs in the background; the test files are shared among one worker per CPU (pytest-xdist,
# each file on one worker, so a file's browser or server is started once).
test: $(STAMP) $(LAB) $(ASSETS) $(PANEL_STAMP)
	PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/python -m pytest -n auto --dist loadfile tests

# The notebooks again under nbval (a second, independent execution; not part of make test).
test-notebooks: $(STAMP) $(ASSETS)
	PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/python -m pytest --nbval-lax book solutions

# The checker and classroom grading alone: nbgrader generate -> submissions -> autograde -> scores.
test-grading: $(STAMP)
	PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/python -m pytest tests/test_nbgrader.py tests/test_grading*.py tests/test_exercise*.py -q

lab: $(STAMP) $(LAB) $(ASSETS)
	PATH="$(CURDIR)/$(BIN):$$PATH" $(BIN)/jupyter lab --notebook-dir=.

exercises: $(STAMP)
	$(BIN)/python -m suspension.exercises --metadata solutions exercises

bench: $(STAMP)
	$(BIN)/python -m pip install --quiet pymoo==0.6.2
	-$(BIN)/python bench/rms_response.py
	-$(BIN)/python bench/evaluate.py
	-$(BIN)/python bench/nsga2_vs_pymoo.py
	-$(BIN)/python bench/optimize.py
	-$(BIN)/python bench/nsga2_scale.py
	-$(BIN)/python bench/rk45_paper_scale.py
	-$(BIN)/python bench/nsga2_in_the_page.py

clean:
	rm -rf _build
