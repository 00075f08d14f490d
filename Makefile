# iadctl: the two commands of the quick start, and the developer's others.
#   make demo   installs what is missing, builds, runs the main job
#   make test   installs what is missing, builds, passes the tests
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3
IADCTL := $(BUILD)/apps/iadctl/iadctl

.PHONY: all deps configure build test demo bench format format-check clean

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# the main job: every experiment of the paper on the simulated IAD (out/report.md), and the
# two figures the README shows
demo: build
	@$(IADCTL) reproduce --config configs/iad4.yaml --out out
	@mkdir -p docs/figures && cp out/fig5.png out/fig7.png docs/figures/

bench: build
	@for b in $(BUILD)/benchmarks/*/*_benchmark; do echo "== $$b"; $$b --benchmark_min_time=0.5; done
	@/usr/bin/python3 benchmarks/ident/peers.py $(BUILD)/benchmarks/ident/ident_benchmark

format:
	@find include src apps tests benchmarks -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

format-check:
	@find include src apps tests benchmarks -name '*.hpp' -o -name '*.cpp' | xargs clang-format --dry-run -Werror

clean:
	@rm -rf $(BUILD)
