# octex: a thin wrapper over CMake + Ninja. All build logic lives in CMake;
# these targets only install the dependencies, configure, build and run.
#
#   make [build]        deps, configure $(BUILD) (Release, -Werror), build on all cores
#   make test           build, then run every test (ctest), failing when any fails
#   make demo           build, then run pipeline_examples/demo.sh
#   make bench          build, then run the benchmarks (when they are built)
#   make test-sanitize  configure $(BUILD_SANITIZE) (Debug, ASan+UBSan), build, test
#   make fuzz-smoke     configure $(BUILD_FUZZ) (clang-14, libFuzzer, ASan+UBSan), build the fuzz
#                       targets, run each for $(FUZZ_SECONDS) s on a copy of its seeds (tests/fuzz)
#   make install        build, then install into $(PREFIX)
#   make format         clang-format every C++ file in place (scripts/format.sh, .clang-format)
#   make lint           check them, naming each file that differs (ctest runs it: cli.format_lint)
#   make clean          remove the build folders
#
# Overridable: BUILD, BUILD_SANITIZE, BUILD_FUZZ, FUZZ_SECONDS, FUZZ_CC, FUZZ_CXX,
# PREFIX, JOBS, CTEST_JOBS, GENERATOR,
# CMAKE_ARGS (extra -D flags for both configures), CTEST_ARGS (e.g. -R octree),
# DETECT_LEAKS (0 to turn LeakSanitizer off), CLANG_FORMAT (the clang-format 14 binary).

BUILD          ?= build
BUILD_SANITIZE ?= build-sanitize
BUILD_FUZZ     ?= build-fuzz
# libFuzzer comes with clang (Debian's clang-14 and libclang-rt-14-dev, scripts/install-deps.sh).
FUZZ_CC        ?= clang-14
FUZZ_CXX       ?= clang++-14
FUZZ_SECONDS   ?= 60
# Test tools that are not Debian packages (scripts/install-test-tools.sh): the glTF-Validator.
TEST_TOOLS     ?= $(abspath $(BUILD))/test-tools
PREFIX         ?= /usr/local
JOBS           ?= $(shell nproc 2>/dev/null || echo 2)
CTEST_JOBS     ?= 2
CMAKE          ?= cmake
CTEST          ?= ctest
CMAKE_ARGS     ?=
CTEST_ARGS     ?=
# Empty: scripts/format.sh takes clang-format-14, else clang-format.
CLANG_FORMAT   ?=
# Ninja when it is installed (scripts/install-deps.sh does not list it), Make otherwise.
GENERATOR      ?= $(if $(shell command -v ninja 2>/dev/null),Ninja,Unix Makefiles)

# LeakSanitizer needs ptrace-like access to the process, which some sandboxes
# deny ("LeakSanitizer has encountered a fatal error"). It was checked to work
# here (a deliberate leak is reported), so leaks are detected; pass
# DETECT_LEAKS=0 on a machine where it does not work.
DETECT_LEAKS   ?= 1
# new_delete_type_mismatch=0: OpenImageIO 2.4's TextureSystem::destroy deletes its
# implementation through the base class (inside libOpenImageIO, not our code).
SANITIZE_ENV    = ASAN_OPTIONS=detect_leaks=$(DETECT_LEAKS):new_delete_type_mismatch=0 \
                  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

.DEFAULT_GOAL := build
.PHONY: all build deps configure test demo bench test-sanitize fuzz-smoke install format lint clean

# run_ctest DIR [ENV...]: every test in DIR, the failures' output shown, and a
# list of what failed at the end; fails when a test fails or none is found.
define run_ctest
	@$(2) $(CTEST) --test-dir $(1) --output-on-failure --no-tests=error -j$(CTEST_JOBS) $(CTEST_ARGS) || { \
	  echo; \
	  echo "==================== make $@: FAILED ===================="; \
	  if [ -s $(1)/Testing/Temporary/LastTestsFailed.log ]; then \
	    echo "These tests failed (their output is above):"; \
	    sed 's/^[0-9]*:/  /' $(1)/Testing/Temporary/LastTestsFailed.log; \
	  else \
	    echo "ctest failed before running the tests (see above)."; \
	  fi; \
	  echo "Rerun one with: $(CTEST) --test-dir $(1) --output-on-failure -R NAME"; \
	  exit 1; }
	@echo "make $@: all tests passed ($(1))"
endef

all: build

deps:
	@bash scripts/install-deps.sh
	@bash scripts/install-test-tools.sh $(TEST_TOOLS)

configure: deps
	$(CMAKE) -S . -B $(BUILD) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=Release -DOCTEX_WERROR=ON \
	  -DOCTEX_TEST_TOOLS_DIR=$(TEST_TOOLS) $(CMAKE_ARGS)

build: configure
	$(CMAKE) --build $(BUILD) -j $(JOBS)

test: build
	$(call run_ctest,$(BUILD))

demo: build
	bash pipeline_examples/demo.sh $(BUILD)/bin

bench: build
	@if [ -x $(BUILD)/bench/octex_bench ]; then \
	  echo "$(BUILD)/bench/octex_bench --benchmark_min_time=0.05"; \
	  $(BUILD)/bench/octex_bench --benchmark_min_time=0.05; \
	else \
	  echo "make bench: no benchmarks built ($(BUILD)/bench/octex_bench is missing)"; \
	fi

test-sanitize: deps
	$(CMAKE) -S . -B $(BUILD_SANITIZE) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=Debug \
	  -DOCTEX_SANITIZE=address,undefined -DOCTEX_BUILD_BENCH=OFF -DOCTEX_TEST_TOOLS_DIR=$(TEST_TOOLS) $(CMAKE_ARGS)
	$(CMAKE) --build $(BUILD_SANITIZE) -j $(JOBS)
	$(call run_ctest,$(BUILD_SANITIZE),$(SANITIZE_ENV))

# Only the fuzz targets and the libraries they link are built (not the tools, nor the tests).
# tests/fuzz/smoke.sh keeps what a target stops on in $(BUILD_FUZZ)/artifacts.
fuzz-smoke: deps
	CC=$(FUZZ_CC) CXX=$(FUZZ_CXX) $(CMAKE) -S . -B $(BUILD_FUZZ) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_COMPILER=$(FUZZ_CXX) -DOCTEX_FUZZ=ON -DOCTEX_SANITIZE=fuzzer-no-link,address,undefined \
	  -DOCTEX_BUILD_TESTS=OFF -DOCTEX_BUILD_BENCH=OFF $(CMAKE_ARGS)
	$(CMAKE) --build $(BUILD_FUZZ) -j $(JOBS) --target octex_fuzz_targets
	@$(SANITIZE_ENV) bash tests/fuzz/smoke.sh $(BUILD_FUZZ)/fuzz $(BUILD_FUZZ)/artifacts $(FUZZ_SECONDS)

install: build
	$(CMAKE) --install $(BUILD) --prefix $(PREFIX)

# The files are scripts/cxx-files.sh's list (lib formats cli tests bench: *.cpp *.h), the
# same for both targets and for ctest's cli.format_lint.
format:
	@CLANG_FORMAT='$(CLANG_FORMAT)' bash scripts/format.sh

lint:
	@CLANG_FORMAT='$(CLANG_FORMAT)' bash scripts/format.sh --check

clean:
	rm -rf $(BUILD) $(BUILD_SANITIZE) $(BUILD_FUZZ)
