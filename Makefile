# Convenience wrapper around CMake: `make run`, `make test`, `make bench`.
# Each target installs missing Debian packages first (scripts/install-deps).

BUILD     ?= build
JOBS      ?= $(shell nproc)
# What a configure needs first; `make test` installs it once, then configures its three builds at
# once (each configure runs its checks' compilers one at a time, a fraction of a core).
DEPS      := deps
GENERATOR := -G Ninja
RELEASE   := $(BUILD)/release
ASAN      := $(BUILD)/asan
TSAN      := $(BUILD)/tsan
DEB       := $(BUILD)/deb
FUZZ_SECONDS ?= 600
# The decoders' targets, then the file readers' and the server's reading of client bytes.
FUZZ_TARGETS := fuzz_cyberglove fuzz_dg5 fuzz_dg16 fuzz_flock fuzz_fastrak fuzz_ultra fuzz_polhemus \
	fuzz_trakstar fuzz_scene_file fuzz_hand_file fuzz_calibration_file fuzz_config fuzz_recording \
	fuzz_protocol fuzz_tls fuzz_web
# Most tests wait on sockets, pipes and timers (the release run keeps under half of two cores
# busy at -j 2), so CTest runs twice as many at once as there are cores; the real-time fidelity
# tests, whose figures need a daemon that keeps its rate, run after them at one per core. A
# test that fails runs once more (its failure stays in the log): at two per core, a test that
# assumed a rate the loaded host did not keep has failed once per full run so far, each fixed
# as found (docs/development.md).
TEST_JOBS  ?= $(shell echo $$(( $(JOBS) * 2 )))
CTEST_ARGS ?= --output-on-failure --timeout 300 --repeat until-pass:2

.PHONY: all deps configure build run test test-release test-asan test-tsan test-fuzz fuzz bench \
	deb format clean

all: build

deps:
	@./scripts/install-deps

# The release build of make test builds and runs the integration, client, packaging-install and
# fidelity tests against the -O2 binaries users run; the unit tests and the decoders' capture
# replays run in the sanitizer build (where their memory and undefined-behaviour errors show),
# which saves building them twice. `make RELEASE_TESTS= test-release` builds them here too.
RELEASE_TESTS ?= -DHANDD_UNIT_TESTS=OFF

# Line tables (-g1) rather than full debug information: perf, backtraces and sanitizer
# reports need no more, and the build compiles faster.
$(RELEASE)/build.ninja: | $(DEPS)
	cmake -S . -B $(RELEASE) $(GENERATOR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
		"-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" -DHANDD_WERROR=ON \
		$(RELEASE_TESTS)

# In the sanitizer builds each unit test executable is one CTest test (or the N shards its file
# asks for), not one per GoogleTest test: a sanitized process start costs some 0.1 s of CPU
# (tests/unit/CMakeLists.txt, HANDD_UNIT_CTEST). `ctest -R` then names executables; the
# executable's --gtest_filter picks a test.
SANITIZER_UNIT_CTEST ?= -DHANDD_UNIT_CTEST=executable

# The sanitizer build is clang's, at -O1 (its tests much faster than at -O0), with the libFuzzer
# targets in it: one build serves the suite under ASan + UBSan and the fuzzing. Line tables
# are all the sanitizers' reports need, and they compile faster than -g, to smaller objects.
$(ASAN)/build.ninja: | $(DEPS)
	cmake -S . -B $(ASAN) $(GENERATOR) -DCMAKE_BUILD_TYPE=Debug \
		"-DCMAKE_CXX_FLAGS_DEBUG=-O1 -gline-tables-only" \
		-DCMAKE_CXX_COMPILER=clang++ -DHANDD_WERROR=ON -DHANDD_SANITIZE=ON -DHANDD_FUZZ=ON \
		-DHANDD_BENCH=OFF $(SANITIZER_UNIT_CTEST)

# ThreadSanitizer at -O1: what its documentation suggests, and a faster compile than -O2.
$(TSAN)/build.ninja: | $(DEPS)
	cmake -S . -B $(TSAN) $(GENERATOR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
		"-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DHANDD_WERROR=ON -DHANDD_TSAN=ON \
		-DHANDD_BENCH=OFF $(SANITIZER_UNIT_CTEST)

configure: $(RELEASE)/build.ninja

build: deps $(RELEASE)/build.ninja
	cmake --build $(RELEASE) -j $(JOBS)

run: build
	./scripts/run-demo $(RELEASE)

test-release: deps $(RELEASE)/build.ninja
	cmake --build $(RELEASE) -j $(JOBS)
	cd $(RELEASE) && ctest $(CTEST_ARGS) -j $(TEST_JOBS) -LE fidelity
	cd $(RELEASE) && ctest $(CTEST_ARGS) -j $(JOBS) -L fidelity

# Every test but the real-time fidelity ones (label fidelity, tests/integration/CMakeLists.txt),
# whose figures need a daemon that keeps its rate: the release run has them. Two per core, as
# the release build's: on a quiet 2-core host the suite took 377 s at one per core and 280 s
# at two (`/usr/bin/time ctest`: 517 s of CPU in those 280 s; docs/development.md).
test-asan: deps $(ASAN)/build.ninja
	cmake --build $(ASAN) -j $(JOBS)
	cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
		UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest $(CTEST_ARGS) -j $(TEST_JOBS) -LE fidelity

# ThreadSanitizer on the tests whose threads share memory (the list: tests/unit/CMakeLists.txt),
# two per core: they wait on their threads and timers (at one per core the run used a fifth of
# the two cores for 117 s; at three per core it took 59 s).
test-tsan: deps $(TSAN)/build.ninja
	cmake --build $(TSAN) -j $(JOBS) --target handd_tsan_tests
	cd $(TSAN) && TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ctest $(CTEST_ARGS) -j $(TEST_JOBS)

# The ASan run includes each fuzz target's short run (CTest label fuzz, HANDD_FUZZ_SECONDS).
# The three in one: the release build, its fidelity tests on a quiet host, then its other
# tests (which wait more than they compute: half of the two cores) while the sanitizer builds
# compile beside them, their output kept in a log printed when both are done; then the ASan
# and TSan tests. The same steps as test-release, test-asan and test-tsan, overlapped.
RELEASE_LOG := $(RELEASE)/ctest-beside-build.log
test: deps
	$(MAKE) --no-print-directory -j 3 -O DEPS= $(RELEASE)/build.ninja $(ASAN)/build.ninja \
		$(TSAN)/build.ninja
	cmake --build $(RELEASE) -j $(JOBS)
	cd $(RELEASE) && ctest $(CTEST_ARGS) -j $(JOBS) -L fidelity
	@echo "release tests (but fidelity) run beside the sanitizer builds; log: $(RELEASE_LOG)"
	@( cd $(RELEASE) && ctest $(CTEST_ARGS) -j $(TEST_JOBS) -LE fidelity ) > $(RELEASE_LOG) 2>&1 & \
	tests=$$!; \
	cmake --build $(ASAN) -j $(JOBS) && \
	cmake --build $(TSAN) -j $(JOBS) --target handd_tsan_tests; built=$$?; \
	wait $$tests; tested=$$?; \
	cat $(RELEASE_LOG); \
	echo "release tests: exit $$tested; sanitizer builds: exit $$built"; \
	[ $$tested -eq 0 ] && [ $$built -eq 0 ]
	cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
		UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest $(CTEST_ARGS) -j $(TEST_JOBS) -LE fidelity
	cd $(TSAN) && TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ctest $(CTEST_ARGS) -j $(TEST_JOBS)

# `make fuzz` runs each libFuzzer target FUZZ_SECONDS (default 600), one at a time; `make
# test-fuzz` only their short runs of `make test`.
fuzz: deps $(ASAN)/build.ninja
	cmake --build $(ASAN) -j $(JOBS) --target $(FUZZ_TARGETS) handd_fuzz_corpus
	./tests/fuzz/run_fuzz.sh $(ASAN) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

test-fuzz: deps $(ASAN)/build.ninja
	cmake --build $(ASAN) -j $(JOBS) --target $(FUZZ_TARGETS) handd_fuzz_corpus
	cd $(ASAN) && ctest $(CTEST_ARGS) -j $(JOBS) -L fuzz

# A Debian package (CPack): binaries, units, sysusers, tmpfiles, config (docs/service.md).
$(DEB)/build.ninja: | deps
	cmake -S . -B $(DEB) $(GENERATOR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHANDD_WERROR=ON \
		-DHANDD_TESTS=OFF -DHANDD_BENCH=OFF -DCMAKE_INSTALL_PREFIX=/usr

deb: deps $(DEB)/build.ninja
	cmake --build $(DEB) -j $(JOBS)
	cd $(DEB) && cpack -G DEB
	@ls $(DEB)/*.deb

bench: build
	./scripts/run-bench $(RELEASE)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD)
