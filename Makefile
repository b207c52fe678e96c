# camboost: a thin front-end to CMake. Each target does its own set-up on a
# fresh Debian 12 machine (installs the Debian packages the build needs).
#
#   make run     build and run the main study on the reference design (out/)
#   make check   build and run the whole test suite (ctest)
#   make bench   build and run the benchmark
#   make docs    the API reference (Doxygen) in build/docs/api/html
#   make install install into PREFIX (default /usr/local; DESTDIR for staging),
#                with the API reference when `make docs` has built it
#   make memcheck the CLI tests under valgrind memcheck (build-memcheck/)
#   make fuzz    build the libFuzzer targets with clang (build-fuzz/), replay
#                their corpora and fuzz each for FUZZ_SECONDS (default 60)
#   make fuzz-replay  only replay the corpora (a regression run)
#   make deps    only install the missing Debian packages
#   make clean   remove build/ and out/

BUILD   ?= build
CMAKE_FLAGS ?=
DEPS    := g++ pkg-config libgsl-dev libjansson-dev libcmocka-dev gnuplot-nox
# the time-domain model (camboost simulate): SUNDIALS CVODES
DEPS    += libsundials-dev
# HDF5 output (map --hdf5, cb_hdf5_write_table; the build goes without it:
# CMake option CAMBOOST_HDF5)
DEPS    += libhdf5-dev
# the Python package's numpy path, tested by make check (skipped without it)
DEPS    += python3-numpy
# design optimisation (camboost optimize): NLopt
DEPS    += libnlopt-dev
# sweeps over several machines (camboost sweep under mpirun): Open MPI
DEPS    += libopenmpi-dev openmpi-bin
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all run check bench docs deps install-pkgs configure build clean memcheck fuzz fuzz-build fuzz-replay

all: build

deps:
	@$(MAKE) --no-print-directory install-pkgs PKGS="$(DEPS)"

install-pkgs:
	@missing=""; \
	for p in $(PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "camboost: installing Debian packages:$$missing"; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# Configure once: CMake runs again only when the build has no cache or a
# CMakeLists.txt / cmake/ file changed (the build itself re-runs CMake when a
# source file is added: the globs are CONFIGURE_DEPENDS); `make configure`
# forces it, e.g. after changing CMAKE_FLAGS.
CONFIGURE_INPUTS := CMakeLists.txt $(wildcard cmake/*)

configure: deps
	@$(MAKE) --no-print-directory -B $(BUILD)/CMakeCache.txt

$(BUILD)/CMakeCache.txt: $(CONFIGURE_INPUTS)
	@$(MAKE) --no-print-directory deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || { cat $(BUILD).configure.log; exit 1; }
	@rm -f $(BUILD).configure.log
	@touch $@

# The build without the directory noise of recursive make: CMake's Makefiles
# are run with --no-print-directory.
build: $(BUILD)/CMakeCache.txt
	@cmake --build $(BUILD) -j $(JOBS) -- --no-print-directory

run: build
	@./$(BUILD)/camboost run -o out

check: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	./$(BUILD)/camboost_bench
	@bash bench/sweep_ranks.sh ./$(BUILD)/camboost .

# install: configure the build for PREFIX, build, install (cmake --install).
PREFIX  ?= /usr/local
.PHONY: install
install:
	@$(MAKE) --no-print-directory configure build CMAKE_FLAGS="$(CMAKE_FLAGS) -DCMAKE_INSTALL_PREFIX=$(abspath $(PREFIX))"
	DESTDIR="$(DESTDIR)" cmake --install $(BUILD)

docs:
	@$(MAKE) --no-print-directory install-pkgs PKGS="doxygen"
	@mkdir -p $(BUILD)/docs/api
	@CAMBOOST_DOCS_OUT=$(BUILD)/docs/api doxygen docs/Doxyfile
	@if [ -s $(BUILD)/docs/api/warnings.log ]; then cat $(BUILD)/docs/api/warnings.log; fi
	@echo "API reference: $(BUILD)/docs/api/html/index.html"

# ---- memcheck and fuzzing (set-ups of their own, not in DEPS) ------------------
MEMCHECK_BUILD ?= build-memcheck
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_DEPS := clang libclang-rt-14-dev libomp-14-dev

# Every CLI test with the tool under valgrind; a log with an error or a
# definite leak fails, whatever the test concluded.
memcheck:
	@$(MAKE) --no-print-directory install-pkgs PKGS="$(DEPS) valgrind"
	@cmake -S . -B $(MEMCHECK_BUILD) $(CMAKE_FLAGS) -DCAMBOOST_VALGRIND=ON > $(MEMCHECK_BUILD).configure.log 2>&1 || { cat $(MEMCHECK_BUILD).configure.log; exit 1; }
	@rm -f $(MEMCHECK_BUILD).configure.log
	@cmake --build $(MEMCHECK_BUILD) -j $(JOBS)
	@rm -rf $(MEMCHECK_BUILD)/memcheck && mkdir -p $(MEMCHECK_BUILD)/memcheck
	@cd $(MEMCHECK_BUILD) && ctest --output-on-failure -j $(JOBS) -R '^cli_' --timeout 1800; rc=$$?; \
	  n=$$(ls memcheck | wc -l); bad=$$(find memcheck -name '*.log' -size +0 | sort); \
	  for f in $$bad; do echo "==== $$f"; cat "$$f"; done; \
	  echo "memcheck: $$n processes checked, $$(echo $$bad | wc -w) with errors or definite leaks"; \
	  [ $$rc -eq 0 ] && [ -z "$$bad" ]

fuzz-build:
	@$(MAKE) --no-print-directory install-pkgs PKGS="$(DEPS) $(FUZZ_DEPS)"
	@cmake -S . -B $(FUZZ_BUILD) $(CMAKE_FLAGS) -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCAMBOOST_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo > $(FUZZ_BUILD).configure.log 2>&1 || { cat $(FUZZ_BUILD).configure.log; exit 1; }
	@rm -f $(FUZZ_BUILD).configure.log
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_targets

fuzz: fuzz-build
	bash tests/fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

fuzz-replay: fuzz-build
	bash tests/fuzz/run.sh $(FUZZ_BUILD) 0

clean:
	rm -rf $(BUILD) out
