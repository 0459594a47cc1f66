# libhevsim: the two commands of the README, on Debian 12 from a clean clone.
#
#   make run     build (Release) and run `hevsim run` on its built-in default: the
#                powersplit-full-hatchback preset over WLTC class 3b
#   make test    the whole check suite (what CI runs):
#                  1. -Werror build, ctest (the Python package's pytest tests too)
#                  2. AddressSanitizer + UndefinedBehaviorSanitizer build (gcc), ctest
#                     (the Python tests report themselves skipped: Python cannot load an ASan library)
#                  3. the C tests (labels unit, integration) under valgrind
#                  4. a build without SUNDIALS and SuiteSparse (CVODE and KLU off) and
#                     without OpenMP and MPI (fleet runs on one thread), ctest
#   make doc     the API reference from the public header (Doxygen): build/doc/html/index.html
#   make clean   remove the build directories made here
#
# Both first run `make deps`, which installs the Debian packages that are
# missing (with apt-get; through sudo when not root). Everything else is plain
# CMake; see docs/building.md.

BUILD_DIR  ?= build
ASAN_DIR   ?= build-asan
PLAIN_DIR  ?= build-nocvode
JOBS       ?= 2
CMAKE      ?= cmake
CTEST      ?= ctest
ASAN_CC    ?= gcc

# libc6-dev and binutils come with g++ anyway; they are named because the
# build needs the C headers and the tests call nm and readelf. The python3-*
# packages are what the Python tests use (/usr/bin/python3 -m pytest; numpy,
# pandas and matplotlib are optional for the package itself). doxygen builds
# the API reference (the test doxygen_zero_warnings; no graphviz: no graphs).
DEB_PACKAGES := cmake make gcc g++ libc6-dev binutils pkg-config \
                libjansson-dev libcsv-dev libcmocka-dev valgrind libsundials-dev libsuitesparse-dev \
                python3 python3-pytest python3-numpy python3-matplotlib python3-pandas \
                libopenmpi-dev openmpi-bin \
                doxygen abigail-tools locales

SANITIZER_ENV := ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# One step after the other; each step is parallel inside (-j $(JOBS)).
.NOTPARALLEL:
MAKEFLAGS += --no-print-directory
.PHONY: run test clean deps doc test-werror test-sanitize test-valgrind test-nocvode validation

# HEVSIM_WERROR is set explicitly: `make test` turns it on in the same build
# directory, and a warning must not stop `make run`.
run: deps
	$(CMAKE) -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DHEVSIM_WERROR=OFF
	$(CMAKE) --build $(BUILD_DIR) -j $(JOBS) --target hevsim_cli
	$(BUILD_DIR)/hevsim run

# The API reference; `make test` checks that Doxygen has no warning about it.
doc: deps
	$(CMAKE) -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DHEVSIM_WERROR=OFF
	$(CMAKE) --build $(BUILD_DIR) --target doc

# Regenerate the table of docs/validation.md from the validation vehicles'
# runs (tests/regression/test_validation.c checks it in `make test`).
validation: deps
	$(CMAKE) -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DHEVSIM_WERROR=OFF
	$(CMAKE) --build $(BUILD_DIR) -j $(JOBS) --target test_validation
	HEVSIM_TEST_DATA=$(CURDIR)/tests/data HEVSIM_VALIDATION_WRITE=1 $(BUILD_DIR)/tests/test_validation

test: deps test-werror test-sanitize test-valgrind test-nocvode
	@echo "make test: all passed (-Werror build, ASan+UBSan, valgrind, without CVODE, KLU, OpenMP and MPI)"

# The library without SUNDIALS and SuiteSparse: everything but the CVODE
# integrator and the calibration builds
# and passes (their tests skip themselves). OpenMP and MPI are off too:
# fleet runs on one thread, and hevsim fleet refuses to run under mpirun.
test-nocvode:
	@echo "== make test 4/4: build without CVODE, KLU, OpenMP and MPI in $(PLAIN_DIR)/, ctest"
	$(CMAKE) -S . -B $(PLAIN_DIR) -DCMAKE_BUILD_TYPE=Release -DHEVSIM_WERROR=ON -DHEVSIM_WITH_CVODE=OFF -DHEVSIM_WITH_KLU=OFF \
	  -DHEVSIM_WITH_OPENMP=OFF -DHEVSIM_WITH_MPI=OFF
	$(CMAKE) --build $(PLAIN_DIR) -j $(JOBS)
	$(CTEST) --test-dir $(PLAIN_DIR) --output-on-failure --no-tests=error -j $(JOBS)

test-werror:
	@echo "== make test 1/4: -Werror build in $(BUILD_DIR)/, ctest"
	$(CMAKE) -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DHEVSIM_WERROR=ON
	$(CMAKE) --build $(BUILD_DIR) -j $(JOBS)
	$(CTEST) --test-dir $(BUILD_DIR) --output-on-failure --no-tests=error -j $(JOBS)

# -O1 -g without NDEBUG: readable reports, and assert() stays on.
test-sanitize:
	@echo "== make test 2/4: ASan+UBSan build in $(ASAN_DIR)/, ctest"
	$(CMAKE) -S . -B $(ASAN_DIR) -DCMAKE_C_COMPILER=$(ASAN_CC) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g" -DHEVSIM_SANITIZE=address,undefined
	$(CMAKE) --build $(ASAN_DIR) -j $(JOBS)
	$(SANITIZER_ENV) $(CTEST) --test-dir $(ASAN_DIR) --output-on-failure --no-tests=error -j $(JOBS)
	@echo "   (python_* skipped here: a Python process cannot load an ASan library; they run in steps 1 and 4)"

# ctest -T memcheck runs valgrind with the options set in CMakeLists.txt
# (--leak-check=full --error-exitcode=9): any error or leak fails its test.
# The valgrind reports of failed tests are printed from the memcheck logs.
test-valgrind:
	@echo "== make test 3/4: C tests under valgrind, in $(BUILD_DIR)/"
	@rm -f $(BUILD_DIR)/Testing/Temporary/MemoryChecker.*.log
	@$(CTEST) --test-dir $(BUILD_DIR) -T memcheck -L '^(unit|integration)$$' --no-tests=error --output-on-failure \
	  -j $(JOBS) || { \
	  for f in $(BUILD_DIR)/Testing/Temporary/MemoryChecker.*.log; do \
	    if [ -s "$$f" ]; then echo "---- $$f"; cat "$$f"; fi; \
	  done; \
	  echo "make test: C tests failed under valgrind (valgrind reports, if any, above)"; exit 1; }

deps:
	@if ! command -v dpkg-query >/dev/null 2>&1; then \
	  echo "deps: dpkg-query not found (not Debian?); install these yourself: $(DEB_PACKAGES)"; \
	  exit 0; \
	fi; \
	missing=""; \
	for p in $(DEB_PACKAGES); do \
	  status=$$(dpkg-query -W -f='$${db:Status-Status}' "$$p" 2>/dev/null || true); \
	  [ "$$status" = installed ] || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "deps: all required packages are installed"; exit 0; fi; \
	echo "deps: missing packages:$$missing"; \
	if [ "$$(id -u)" = 0 ]; then sudo=""; \
	elif command -v sudo >/dev/null 2>&1; then sudo="sudo"; \
	else echo "deps: not root and no sudo; as root run: apt-get install$$missing" >&2; exit 1; fi; \
	$$sudo env DEBIAN_FRONTEND=noninteractive apt-get update && \
	$$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) $(PLAIN_DIR)
