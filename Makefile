# Thin wrapper over CMake. Every target first makes sure the Debian packages are there
# (scripts/install-deps.sh does nothing when pkg-config already finds them).
BUILD      ?= build
BUILD_ASAN ?= build-asan
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=

.PHONY: all deps build demo test test-unit test-corpus test-asan bench fuzz samples format clean install

all: build

deps:
	@./scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DSC_WERROR=ON $(CMAKE_ARGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# Renders the bundled sample model headless and prints what it did.
demo: build
	@mkdir -p out
	./$(BUILD)/splinecast demo -o out/demo.png

# The whole suite: unit tests, the real-data corpus tests (they skip with a message when
# ../shared/data is absent), the replay of tests/fuzz-regressions/ and the timed fuzz run of every
# parser (ctest fuzz_harnesses: 20 s per harness under ASan+UBSan with a fixed seed, skipped with a
# message without clang; fuzz/README.md).
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-unit: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L unit

test-corpus: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L corpus

# AddressSanitizer + UndefinedBehaviorSanitizer build of the same suite (not part of `make test`).
# TESTS=regex runs only the matching tests, e.g. TESTS='api|cmd|view|frame' (public API and CLI).
TESTS ?= .
test-asan: deps
	cmake -S . -B $(BUILD_ASAN) -DSC_WERROR=ON -DSC_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug $(CMAKE_ARGS)
	cmake --build $(BUILD_ASAN) -j $(JOBS)
	cd $(BUILD_ASAN) && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j $(JOBS) -LE fuzz -R '$(TESTS)'

# Thesis tables (3.3 on CPU and GPU, 3.4); each appends its table with machine and date.
bench: build
	./$(BUILD)/splinecast bench trim --append bench/RESULTS.md
	./$(BUILD)/splinecast bench trim --gpu --append bench/RESULTS.md
	./$(BUILD)/splinecast bench aa --append bench/RESULTS.md
	./$(BUILD)/splinecast bench iso --append bench/RESULTS.md
	./$(BUILD)/splinecast bench oit --svg bench/oit_planes.svg --append bench/RESULTS.md

# Headers, static + shared library, splinecast.pc and the CMake package under $(PREFIX).
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# libFuzzer harnesses (fuzz/README.md): replays tests/fuzz-regressions/, then fuzzes each parser
# for FUZZ_SECONDS under ASan+UBSan (clang, build-fuzz/); findings land in build-fuzz/artifacts.
FUZZ_SECONDS ?= 60
fuzz: deps
	./scripts/fuzz.sh --seconds $(FUZZ_SECONDS) --jobs $(JOBS)

samples: build
	./$(BUILD)/gen_samples samples

format:
	clang-format -i $$(git ls-files '*.c' '*.h')

clean:
	rm -rf $(BUILD) $(BUILD_ASAN) out
