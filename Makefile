# Thin wrapper around CMake. `make tables` is the main job, `make test` builds and tests.
BUILD_DIR   ?= build
ASAN_DIR    ?= build-asan
JOBS        ?= $(shell nproc 2>/dev/null || echo 2)
WERROR      ?= $(if $(CI),ON,OFF)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test tables test-sanitize bench notebooks fuzz clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DHEAVEKIT_WERROR=$(WERROR) $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

tables: build
	@$(BUILD_DIR)/bin/heavekit sweep --config tables/default.json --out tables --jobs $(JOBS)
	@$(BUILD_DIR)/bin/heavekit sweep-higher-order --config tables/default.json --out tables --jobs $(JOBS)

test-sanitize: deps
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEAVEKIT_SANITIZE=ON -DHEAVEKIT_WERROR=$(WERROR) -DHEAVEKIT_BENCHMARKS=OFF > /dev/null
	@cmake --build $(ASAN_DIR) -j $(JOBS)
	@cd $(ASAN_DIR) && ctest --output-on-failure -j $(JOBS)

fuzz:
	@scripts/install-deps.sh fuzz
	@scripts/run-fuzz.sh

notebooks: build
	@scripts/install-deps.sh notebooks
	@scripts/run-notebooks.sh

bench: build
	@$(BUILD_DIR)/bin/heavekit_bench

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) build-fuzz
