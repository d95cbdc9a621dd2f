# The commands of README.md:
#   make demo     installs missing Debian packages, builds, runs the paper's demonstration
#   make test     installs missing Debian packages, builds, runs every test with ctest
#   make fuzz     installs clang 16, builds the libFuzzer harnesses of tests/fuzz in
#                 FUZZ_BUILD and runs each for FUZZ_SECONDS on its corpus (README.md)
#   make install  builds, then installs into PREFIX the program (bin/selfassess), the
#                 libraries (lib), their headers (include/selfassess), the CMake package
#                 (lib/cmake/selfassess) and the Nao library and demo script
#                 (share/selfassess/nao)
#   make stress   builds, then runs the crash stress test: STRESS_TRIALS trials (1000 by
#                 default) of writers killed with SIGKILL (tests/stress/crash_stress.py)
# Variables: BUILD (build directory), BUILD_TYPE, WERROR=ON (warnings as errors),
# SANITIZE=ON (address + undefined behaviour sanitizers, in build-asan by default),
# FUZZ_BUILD (build-fuzz), FUZZ_SECONDS (60 per harness), FUZZ_HARNESSES (all five),
# FUZZ_CXX (clang++-16), FUZZ_CXXFLAGS (-O1 -gline-tables-only), FUZZ_FLAGS (more libFuzzer flags),
# PREFIX (where make install installs: /usr/local by default, which needs root;
# make install PREFIX=$HOME/.local does not).

BUILD ?= build
BUILD_TYPE ?= RelWithDebInfo
WERROR ?= OFF
SANITIZE ?= OFF
JOBS ?= $(shell nproc)
DEMO_DIR ?= out/demo
PREFIX ?= /usr/local
STRESS_TRIALS ?= 1000
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_HARNESSES ?= term library chat_script utterance store
FUZZ_CXX ?= clang++-16
# -O1 and line tables only: builds twice as fast as -O2 -g, still symbolizes stacks;
# no -DNDEBUG, so that asserts in the code under test are findings too.
FUZZ_CXXFLAGS ?= -O1 -gline-tables-only

.PHONY: all deps configure build demo test bench asan stress fuzz install clean

all: build

deps:
	scripts/install-deps

configure: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
	  -DSELFASSESS_WERROR=$(WERROR) -DSELFASSESS_SANITIZE=$(SANITIZE)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	rm -rf $(DEMO_DIR)
	$(BUILD)/cli/selfassess demo --out $(DEMO_DIR)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	scripts/run-benchmarks $(BUILD)

stress: build
	python3 tests/stress/crash_stress.py --binary $(BUILD)/cli/selfassess --trials $(STRESS_TRIALS)

asan:
	$(MAKE) test BUILD=build-asan BUILD_TYPE=Debug SANITIZE=ON

fuzz:
	scripts/install-deps --fuzz
	cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(FUZZ_CXXFLAGS)" \
	  -DCMAKE_CXX_COMPILER=$(FUZZ_CXX) -DSELFASSESS_FUZZ=ON
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_HARNESSES))
	scripts/run-fuzzers $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_HARNESSES)

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD) build-asan $(FUZZ_BUILD) out
