# bicycle_sim: `make run`, `make test`, `make bench` set up .venv themselves on first use.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.bicycle_sim-installed
JS_STAMP := test/js/node_modules/.installed
DURATION ?= 10
SPEED ?= 4.6
CONTROLLER ?= 0
FOXGLOVE_PORT ?= 0

.PHONY: setup run test bench generate clean chromium-for-tests

# The vendored interface packages (interfaces/) are generated into the venv where they do not
# import (tools/build_interfaces.py; a few minutes on 2 cores the first time).
INTERFACE_FILES := $(wildcard interfaces/*/* interfaces/*/*/*) tools/build_interfaces.py \
	tools/interfaces_fixup.cmake

$(STAMP): requirements.txt setup.py setup.cfg package.xml $(INTERFACE_FILES)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	$(PY) tools/build_interfaces.py
	touch $(STAMP)

setup: $(STAMP)

# Build the generated-code cache ahead of time (otherwise the first simulation builds it).
generate: setup
	$(VENV)/bin/bicycle_sim generate

# The main job on the built-in default: the ROS 2 node with the seed's scenario (benchmark
# bicycle, 4.6 m/s, roll rate 0.5 rad/s) in real time for $(DURATION) s (0: until Ctrl-C),
# recorded under runs/, then the analysis summary.  CONTROLLER=1 adds the balance controller
# in its own process; SPEED sets the initial and target speed (e.g. SPEED=2.0, which the
# bicycle alone cannot ride); FOXGLOVE_PORT=8765 serves it live to the Foxglove app.
run: setup
	$(VENV)/bin/bicycle_sim demo --duration $(DURATION) --speed $(SPEED) \
		--foxglove-port $(FOXGLOVE_PORT) $(if $(filter 1,$(CONTROLLER)),--controller)

# The npm packages of test/test_foxglove_decode.py (the Foxglove app's MCAP and ROS 2 decoders,
# pinned in test/js/package-lock.json).  Without npm that test skips.
$(JS_STAMP): test/js/package.json test/js/package-lock.json
	@if command -v npm >/dev/null 2>&1; then \
		cd test/js && npm ci --no-audit --no-fund && touch node_modules/.installed; \
	else \
		echo 'npm not found: not installing test/js (test/test_foxglove_decode.py skips)'; \
	fi

# Chromium for test/test_view.py (the `bicycle_sim view` page in a headless browser): installed
# with apt-get where it is missing and we are root (quietly, never failing the build);
# otherwise that test skips.
chromium-for-tests:
	@if command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 \
		|| command -v google-chrome >/dev/null 2>&1; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
		echo 'installing chromium (apt-get) for test/test_view.py'; \
		{ DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null 2>&1 \
		|| { apt-get update -qq >/dev/null 2>&1 && DEBIAN_FRONTEND=noninteractive \
		apt-get install -y -qq chromium >/dev/null 2>&1; }; } \
		|| echo 'chromium could not be installed: test/test_view.py skips its browser test'; \
	else \
		echo 'chromium not found: test/test_view.py skips its browser test'; \
	fi

# The whole suite; pytest's exit code 5 (no test selected) is not a failure.
test: setup $(JS_STAMP) chromium-for-tests
	$(PY) -m pytest -q test; rc=$$?; if [ $$rc -eq 5 ]; then rc=0; fi; exit $$rc

bench: setup
	$(PY) benchmarks/bench_core.py
	$(PY) benchmarks/bench_build.py
	$(PY) benchmarks/bench_node.py
	$(PY) benchmarks/bench_lockstep.py
	$(PY) benchmarks/bench_batch.py
	$(PY) benchmarks/bench_sweep.py
	$(PY) benchmarks/bench_envs.py

clean:
	rm -rf build install log .pytest_cache
