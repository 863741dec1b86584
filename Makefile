# trackstab_exact — every target creates and uses the local virtual environment .venv
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: demo test test-slow derive derive-check bench figures readme-table clean venv

$(STAMP): pyproject.toml derivations/requirements.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -e '.[dev,notebooks,atlas]' -r derivations/requirements.txt
	touch $(STAMP)

venv: $(STAMP)

## The main job: resonance tables, a critical velocity, a figure.
demo: $(STAMP)
	$(PY) scripts/demo.py

## The default (fast) test suite.
test: $(STAMP)
	$(PY) -m pytest -q

## Only the tests marked slow.
test-slow: $(STAMP)
	$(PY) -m pytest -q -m slow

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

## Regenerate the README's table of the paper's values next to ours.
readme-table: $(STAMP)
	$(PY) scripts/reference_table.py

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis figures
