# bicycle_sim: `make run`, `make test`, `make bench` set up .venv themselves on first use.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.bicycle_sim-installed
DURATION ?= 10

.PHONY: setup run test bench generate clean

$(STAMP): requirements.txt setup.py setup.cfg package.xml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

setup: $(STAMP)

# Build the generated-code cache ahead of time (otherwise the first simulation builds it).
generate: setup
	$(VENV)/bin/bicycle_sim generate

# The main job on the built-in default: the seed's scenario (benchmark bicycle, 4.6 m/s,
# roll rate 0.5 rad/s), headless, for $(DURATION) s.
run: setup
	$(VENV)/bin/bicycle_sim simulate --duration $(DURATION)

# The whole suite; pytest's exit code 5 (no test selected) is not a failure.
test: setup
	$(PY) -m pytest -q test; rc=$$?; if [ $$rc -eq 5 ]; then rc=0; fi; exit $$rc

bench: setup
	$(PY) benchmarks/bench_core.py

clean:
	rm -rf build install log .pytest_cache
