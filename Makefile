# Two commands on a fresh clone:  make run   and   make test
VENV   ?= .venv
PY     := $(VENV)/bin/python
WCSPH  := $(VENV)/bin/wcsph
STAMP  := $(VENV)/.installed
PYTHON ?= python3

.PHONY: venv run test bench bench-long bench-viscosity validate validate-beach schema clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

## run the default deck (the paper's dam break) into runs/dam_break_martin_moyce/
run: $(STAMP)
	$(WCSPH) run decks/dam_break_martin_moyce.toml --force

## the test suite (about 10 minutes on 2 cores, numba compile included)
test: $(STAMP)
	$(PY) -m pytest -q

## speed: particle-steps/s at ~5k, 20k, 80k particles, compile and warm start-up time
bench: $(STAMP)
	$(PY) -m wcsph.bench

## cost of laminar + SPS against artificial viscosity (20k particles, one process)
bench-viscosity: $(STAMP)
	$(PY) -m wcsph.bench --viscosity

## memory and file growth over 1e5 steps (a few minutes)
bench-long: $(STAMP)
	$(PY) -m wcsph.bench --long 100000

## validation (cases 1, 2, 4 at the paper's resolution, case 3 at d/dx = 20; case 1 also at a/dx = 20, 33, 100):
## CSV, PNG, JSON under docs/validation/ and the report docs/validation.md (about 10 minutes)
validate: $(STAMP)
	$(PY) -m wcsph.validation.dambreak
	$(PY) -m wcsph.validation.solitary
	$(PY) -m wcsph.validation.flap
	$(PY) -m wcsph.validation.report

## cases 5-7, the breaking beach (H0/h0 = 0.4 at dx = 1 cm, ~8 minutes; the paper's dx = 0.5 cm: --set particles.dx=0.005)
validate-beach: $(STAMP)
	$(PY) -m wcsph.validation.beach --set particles.dx=0.01
	$(PY) -m wcsph.validation.report

## the deck JSON Schema shipped for editors
schema: $(STAMP)
	$(WCSPH) schema --out wcsph/schema/deck.schema.json

clean:
	rm -rf runs validation bench .pytest_cache
