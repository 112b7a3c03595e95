# lcplan: the two commands a user needs are `make demo` and `make test`; both install missing
# Debian packages first (deploy/install-deps.sh), so each works on a fresh Debian 12 machine.
BUILD_DIR ?= build
BUILD_TYPE ?= RelWithDebInfo
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test test-browser test-sanitize thread-safety demo bench fuzz models image image-test clean format

all: build

deps:
	@bash deploy/install-deps.sh

configure:
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)
	@if [ -x $(BUILD_DIR)/bin/lcplan-prep ]; then bash deploy/bundle-maps.sh $(BUILD_DIR); fi

test: deps build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 600

# Only the browser test of `lcplan web` (headless chromium; `make test` runs it too): screenshots
# in $(BUILD_DIR)/web-screenshots/.
test-browser: deps build
	@cd $(BUILD_DIR) && ctest --output-on-failure -L browser --no-tests=error --timeout 600

# The tests under AddressSanitizer + UBSan (whole suite; SANITIZE_TESTS=regex restricts it), then
# the concurrency tests under ThreadSanitizer, in $(BUILD_DIR)-asan and $(BUILD_DIR)-tsan.
SANITIZE_TESTS ?=
test-sanitize: deps build
	@bash tests/sanitizers/run.sh $(BUILD_DIR) $(JOBS) '$(SANITIZE_TESTS)'

# Clang's thread-safety analysis (-Wthread-safety -Werror=thread-safety) over every source that
# uses lcplan/sync/mutex.h, with the include paths of $(BUILD_DIR) (ctest runs it too, as
# sync_thread_safety_test, when clang++-14 is installed).
thread-safety: build
	@bash deploy/install-deps.sh --fuzz
	@python3 tests/sync/thread_safety_check.py $(BUILD_DIR) clang++-14

demo: deps build
	@bash deploy/demo.sh $(BUILD_DIR)

bench: deps build
	@bash bench/run.sh $(BUILD_DIR)

fuzz: deps build
	@bash deploy/install-deps.sh --fuzz
	@cmake -S . -B $(BUILD_DIR)-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DLCPLAN_BUILD_FUZZERS=ON \
	  -DLCPLAN_SANITIZE=address -DLCPLAN_BUILD_BENCHMARKS=OFF > /dev/null
	@cmake --build $(BUILD_DIR)-fuzz -j $(JOBS) --target lcplan-fuzzers
	@ln -sfn "$(abspath $(BUILD_DIR))/maps" $(BUILD_DIR)-fuzz/maps  # the request path's bundle
	@bash tests/fuzz/run.sh $(BUILD_DIR)-fuzz

# The server's container image (docker, buildah or podman; deploy/image.sh says how), and its
# test: the image's entrypoint serving a plan, a prediction and /metrics, then SIGTERM -> exit 0.
# `make image-test` builds the host's client and the image first, so it passes on a clean clone.
image:
	@bash deploy/image.sh build

image-test: build image
	@BUILD_DIR=$(BUILD_DIR) bash deploy/image.sh test

# `make models` reproduces the shipped models; `make models ROBOT=robots/mine.yaml` trains one
# model for that robot file instead (models/mine.lcm), with the shipped recipe of its system. Both
# print each model's evaluation against its targets (deploy/make-models.sh).
ROBOT ?=
models: deps build
	@ROBOT=$(ROBOT) bash deploy/make-models.sh $(BUILD_DIR)

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR)-fuzz $(BUILD_DIR)-asan $(BUILD_DIR)-tsan
