# Two entry points for a fresh machine: `make demo` and `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= outputs
# numba's compiled kernels are cached here so later runs start warm.
export NUMBA_CACHE_DIR := $(CURDIR)/.numba_cache

.PHONY: demo test test-fast bench install kernels clean

# Python writes each module's bytecode when it is first imported, so only what runs is compiled
# (a fifth of the environment's modules), once; a shell that asks for no bytecode files would
# have every process compile every module it imports again.
unexport PYTHONDONTWRITEBYTECODE

# pip enters the environment from the interpreter's own pip where it has one (seconds), else by
# ensurepip; the newest pip then installs (it resolves in about half the time of older ones).
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv --without-pip $(VENV)
	$(BIN)/python -m pip --version >/dev/null 2>&1 || $(PYTHON) -m pip --python $(BIN)/python install -q pip \
		|| $(BIN)/python -m ensurepip
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q --no-compile -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

# The compiled kernels, the platforms compiled in parallel processes on a fresh machine
# (minutes); with a warm cache this only loads them.
kernels: $(STAMP)
	$(BIN)/python -m platform_suspension.simulation.precompile

demo: kernels
	$(BIN)/platform-suspension reproduce --out $(OUT)

# The suite in one worker process per core (pytest-xdist).
test: kernels
	$(BIN)/python -m pytest -q -n auto --dist loadgroup

# Without the recalibration tests (marked slow).
test-fast: kernels
	$(BIN)/python -m pytest -q -n auto --dist loadgroup -m "not slow"

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_models.py
	$(BIN)/python benchmarks/bench_c_rk4.py
	$(BIN)/python benchmarks/bench_linear.py
	$(BIN)/python benchmarks/bench_seat_study.py
	$(BIN)/python benchmarks/bench_plate.py
	$(BIN)/python benchmarks/bench_reproduction.py
	$(BIN)/python benchmarks/bench_loader.py
	$(BIN)/python benchmarks/bench_fleet.py

clean:
	rm -rf $(VENV) .numba_cache $(OUT) build src/*.egg-info
