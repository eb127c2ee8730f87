# The README's quick start: `make run` and `make test`. Both install what is
# missing (Debian packages, scripts/install-deps.sh), configure and build
# into build/. CMAKE_FLAGS passes extra options to CMake.
BUILD ?= build
CMAKE_FLAGS ?=
ARGS ?=

.PHONY: all deps build run test asan bench clean

all: build

deps:
	@sh scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null
	cmake --build $(BUILD) -j 2

run: build
	./$(BUILD)/stickslip $(ARGS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j 2

# The suite built with AddressSanitizer and UndefinedBehaviorSanitizer.
asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSTICKSLIP_SANITIZE=ON -DSTICKSLIP_WERROR=ON >/dev/null
	cmake --build build-asan -j 2
	ctest --test-dir build-asan --output-on-failure -j 2

bench: build
	./$(BUILD)/bench/bench_core

clean:
	rm -rf $(BUILD) build-asan

# The README's pictures: docs/summary.png (Figs. 2-6 on one page) and
# docs/stability-map.png (mu_S x rpm map with the exact boundary).
.PHONY: figures
figures: build
	./$(BUILD)/stickslip plot --what all -o docs/summary.png </dev/null
	./$(BUILD)/stickslip map --x friction.mu_s=0.5:1:400 --y drive.rpm=20:200:300 --quiet \
	    -o /dev/null --image docs/stability-map.png </dev/null

# Side by side with SciPy, GSL and SUNDIALS on the same map (bench/peers/);
# installs those benchmark-only packages (install-deps.sh --bench).
.PHONY: bench-peers
bench-peers: build
	sh bench/peers/run.sh
