# trackstab_exact — every target creates and uses the local virtual environment .venv
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: demo test test-slow test-cluster derive derive-check bench figures notebooks readme-table atlas-demo wheel-check clean venv

$(STAMP): pyproject.toml derivations/requirements.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -e '.[dev,notebooks,atlas]' -r derivations/requirements.txt
	touch $(STAMP)

venv: $(STAMP)

## The main job: resonance tables, a critical velocity, a figure.
demo: $(STAMP)
	$(PY) scripts/demo.py

## The default (fast) test suite, on TEST_WORKERS processes (pytest-xdist; 0 runs it in this one).
TEST_WORKERS ?= 2
test: $(STAMP)
	$(PY) -m pytest -q -n $(TEST_WORKERS)

## Only the tests marked slow.
test-slow: $(STAMP)
	$(PY) -m pytest -q -m slow

## The atlas on a real cluster (slow, ~1 min, in CI): a dask scheduler and two workers on localhost,
## one SIGKILLed mid-run, the store compared with a serial run (tests/parameter_atlas/test_atlas_cluster.py).
test-cluster: $(STAMP)
	$(PY) -m pytest -q -m slow tests/parameter_atlas/test_atlas_cluster.py

## Build the sdist and the wheel, install the wheel into a fresh venv (not .venv) and run the CLI
## from outside the checkout (scripts/wheel_check.sh; PYTHON picks the interpreter).
wheel-check:
	PYTHON=$(PYTHON) bash scripts/wheel_check.sh

## Regenerate trackstab_exact/_generated from derivations/.
derive: $(STAMP)
	PYTHONHASHSEED=0 $(PY) derivations/generate.py

## Fail if the committed generated code differs from what the generator writes.
derive-check: $(STAMP)
	@tmp=$$(mktemp -d); \
	PYTHONHASHSEED=0 $(PY) derivations/generate.py $$tmp >/dev/null && \
	diff -r -x __pycache__ $$tmp trackstab_exact/_generated && echo "derive-check: generated code is current"; \
	rc=$$?; rm -rf $$tmp; exit $$rc

## Benchmarks (tables printed to the terminal).
bench: $(STAMP)
	$(PY) bench/run.py

## Every reproduced figure into figures/.
figures: $(STAMP)
	$(PY) scripts/figures.py

## Execute the notebooks of Figs. 17–19 at full resolution into docs/notebooks/ (.ipynb with outputs
## + .html).  `make notebooks TRACKSTAB_FAST=1`: a quick check, written into build/notebooks-fast/.
notebooks: $(STAMP)
	TRACKSTAB_FAST=$(TRACKSTAB_FAST) $(PY) scripts/notebooks.py

## The documentation site into build/docs (Sphinx, docs/conf.py: the README, docs/*.md, the executed
## notebooks with their stored outputs, the API reference of trackstab_exact.__all__), from a clean
## build dir, warnings as errors; then an offline link check (external URLs skipped).  Installs the
## `docs` extra into .venv if it is missing.
.PHONY: docs
docs: $(STAMP)
	@$(PY) -c "import sphinx, myst_parser, myst_nb, furo" 2>/dev/null || \
		$(PY) -m pip install -q --disable-pip-version-check -e '.[docs]'
	rm -rf build/docs
	$(PY) -m sphinx -b html -W --keep-going -q -d build/docs/.doctrees docs build/docs
	$(PY) -m sphinx -b linkcheck -W --keep-going -q -d build/docs/.doctrees docs build/docs/.linkcheck
	@echo "docs: build/docs/index.html"

## Regenerate the README's table of the paper's values next to ours.
readme-table: $(STAMP)
	$(PY) scripts/reference_table.py

## A small critical-velocity atlas end to end (dask LocalCluster -> Zarr store -> heat map) in atlas_demo/.
atlas-demo: $(STAMP)
	$(VENV)/bin/trackstab atlas run --preset case3 --axis kappa_p log 0.01 0.3 5 --axis kappa_b log 1 10 5 \
		--damping 0.1 --eta-M 60 --alpha 0.3 1.5 --store atlas_demo/atlas.zarr
	$(VENV)/bin/trackstab atlas plot atlas_demo/atlas.zarr --x kappa_p --y kappa_b --var mass_cv \
		--out atlas_demo/mass_cv.png
	$(VENV)/bin/trackstab atlas plot atlas_demo/atlas.zarr --x kappa_p --var mass_cv --sel kappa_b=3 \
		--out atlas_demo/mass_cv_kappa_p.png

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis figures atlas_demo
