# SPDX-License-Identifier: MIT
# The two commands of the README: `make demo` (segment the bundled sample) and `make test`.
MAKEFLAGS += --no-print-directory
BUILD ?= build
ASAN_BUILD ?= build-asan
JOBS ?= $(shell nproc)
CLI = $(BUILD)/apps/mocapseg-cli
# The Python package is built and tested in a virtual environment with nanobind from PyPI.
VENV ?= $(BUILD)/venv

.PHONY: deps python-deps configure build demo test validate sanitize fuzz bench clean

deps:
	@scripts/install-deps.sh

python-deps: deps
	@scripts/python-venv.sh $(VENV)

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

# Everything: library, CLI, tests, benchmark and the Python package.
build: python-deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DMOCAPSEG_BUILD_PYTHON=ON \
	  -DPython_EXECUTABLE=$(abspath $(VENV))/bin/python -DPython3_EXECUTABLE=$(abspath $(VENV))/bin/python >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# Only what the demo runs: the library and mocapseg-cli.
demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target mocapseg-cli
	$(CLI) --format text data/sample.amc
	$(CLI) data/sample.amc
	$(CLI) eval --truth data/sample_truth.tsv data/sample.amc

test: build
	ctest --test-dir $(BUILD) -j $(JOBS) --output-on-failure -LE validate
	scripts/check-consumer.sh $(BUILD)
	scripts/check-layers.sh

# Leave-one-recording-out, derived-set and sensitivity tables on the development recordings (../shared/data).
validate: deps
	@scripts/validate.sh $(BUILD)

# -O1 -g1: what ASan recommends for its reports (line tables are enough for the stacks), and it
# compiles much faster than -O2 -g in the CI, which builds everything four times.
sanitize: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
	  -DMOCAPSEG_SANITIZE=ON >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir $(ASAN_BUILD) -j $(JOBS) --output-on-failure -LE validate

fuzz: deps
	scripts/fuzz.sh 60

bench: build
	$(BUILD)/bench/mocapseg-bench

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
