# Thin wrapper around CMake. `make tables` is the main job, `make test` builds and tests.
BUILD_DIR   ?= build
ASAN_DIR    ?= build-asan
JOBS        ?= $(shell nproc 2>/dev/null || echo 2)
WERROR      ?= $(if $(CI),ON,OFF)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test tables test-sanitize bench notebooks fuzz embedded clean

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
	@for c in tables/controller/*.json; do case $$c in *heave_*) continue ;; esac; \
	  $(BUILD_DIR)/bin/heavekit sweep --quiet --config $$c --out tables/controller --jobs $(JOBS) || exit 1; \
	  if grep -q '"higher_order"' $$c; then \
	    $(BUILD_DIR)/bin/heavekit sweep-higher-order --config $$c --out tables/controller --jobs $(JOBS) > /dev/null || exit 1; fi; \
	done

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

# The firmware cross-built for Cortex-M4F and M7, run under QEMU, compared with the host, and
# its footprint table printed (scripts/embedded.sh, docs/embedded.md).
embedded: build
	@scripts/embedded.sh

bench: build
	@$(BUILD_DIR)/bin/heavekit_bench

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) build-fuzz build-embedded
