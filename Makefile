# The README's quick start: `make run` and `make test`. Both install what is
# missing (Debian packages, scripts/install-deps.sh), configure and build
# into build/. CMAKE_FLAGS passes extra options to CMake.
BUILD ?= build
CMAKE_FLAGS ?=
ARGS ?=

.PHONY: all deps deps-test build compile run test asan bench clean python

all: build

# What running needs (make run); the tests need a few more (make test).
deps:
	@sh scripts/install-deps.sh

deps-test:
	@sh scripts/install-deps.sh --test

compile:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null
	cmake --build $(BUILD) -j 2

build: deps
	@$(MAKE) --no-print-directory compile

run: build
	./$(BUILD)/stickslip $(ARGS)

test: deps-test
	@$(MAKE) --no-print-directory compile
	ctest --test-dir $(BUILD) --output-on-failure -j 2

# The Python package (issue 16, docs/python.md) in one command: the Debian
# packages it needs (install-deps.sh --python), the build (the extension in
# build/python/stickslip), then the package installed by
# scripts/install-python.sh into the virtual environment PYTHON_VENV (.venv,
# with the system's site packages: Debian's NumPy), or with
# PYTHON_INSTALL=user into the interpreter's user site.
PYTHON_INSTALL ?= venv
PYTHON_VENV ?= .venv
python:
	@sh scripts/install-deps.sh --python
	@$(MAKE) --no-print-directory compile CMAKE_FLAGS="$(CMAKE_FLAGS) -DSTICKSLIP_PYTHON=ON"
	@sh scripts/install-python.sh $(BUILD) $(PYTHON_INSTALL) $(PYTHON_VENV)

# The suite built with AddressSanitizer and UndefinedBehaviorSanitizer.
asan: deps-test
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSTICKSLIP_SANITIZE=ON -DSTICKSLIP_WERROR=ON >/dev/null
	cmake --build build-asan -j 2
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp ctest --test-dir build-asan --output-on-failure -j 2

bench: build
	./$(BUILD)/bench/bench_core
	./$(BUILD)/bench/bench_chain
	./$(BUILD)/bench/bench_startup ./$(BUILD)/stickslip
	./$(BUILD)/bench/bench_map
	./$(BUILD)/bench/bench_dstring
	./$(BUILD)/bench/bench_fit

clean:
	rm -rf $(BUILD) build-asan build-tsan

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

# libFuzzer targets with AddressSanitizer + UBSan, built with clang (fuzz/README.md):
# each runs FUZZ_SECONDS on a copy of its seed corpus; fails on any finding.
FUZZ_SECONDS ?= 60
.PHONY: fuzz
fuzz: deps-test
	$(MAKE) -C fuzz run FUZZ_SECONDS=$(FUZZ_SECONDS)

# Valgrind memcheck (issue 5): every C unit test in $(BUILD)/tests (test_*,
# found there, longest first) and a representative set of CLI runs, each under
# memcheck, MEMCHECK_JOBS at a time; any memory error or definitely/indirectly lost
# block fails. Logs stay in $(BUILD)/memcheck/. tests/valgrind.supp lists and
# explains the third-party blocks it suppresses (PLplot's cairo driver:
# fontconfig, pango, cairo, ltdl; libgomp's thread TLS). test_format's own
# checks fail under valgrind, whose x87 arithmetic has 64-bit, not 80-bit,
# long double precision (the CSV formatter relies on 80 bits): for it only
# memcheck's verdict counts. STICKSLIP_MEMCHECK=1 in the tests' environment
# leaves out the distributed tests' lumped-convergence runs (CVODE at 25 to
# 100 elements, minutes under valgrind; that code is memcheck's in
# test_chain_cvode) and test_dstring_lugre's sigma_0 limit (distributed runs
# whose code its other runs cover).
VALGRIND = STICKSLIP_MEMCHECK=1 valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
	--suppressions=$(CURDIR)/tests/valgrind.supp
MEMCHECK_DIR = $(abspath $(BUILD))/memcheck
MEMCHECK_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
# Unit tests to leave out by name (local use), e.g. MEMCHECK_SKIP="test_properties test_long_run".
MEMCHECK_SKIP ?=
# One run: NAME EXPECTED-EXIT (or any) COMMAND...; prints one line, leaves NAME.fail if it fails.
define MEMCHECK_RUN
name=$$1 want=$$2; shift 2; t0=$$(date +%s)
$(VALGRIND) --log-file=$$name.log "$$@" </dev/null >$$name.out 2>&1; st=$$?
lost=$$(sed -n "s/^==[0-9]*== *\(definitely\|indirectly\|possibly\) lost: \([0-9,]*\) bytes.*/\1 \2,/p" $$name.log | tr "\n" " ")
took="$$(( $$(date +%s) - t0 )) s"
if ! grep -q "ERROR SUMMARY: 0 errors" $$name.log; then
    echo "memcheck: FAIL $$name: $$(sed -n "s/^==[0-9]*== ERROR SUMMARY: //p" $$name.log); $$lost see $(MEMCHECK_DIR)/$$name.log"; touch $$name.fail
elif [ "$$want" != any ] && [ $$st -ne $$want ]; then
    echo "memcheck: FAIL $$name: exit $$st, expected $$want (see $(MEMCHECK_DIR)/$$name.out)"; touch $$name.fail
else
    echo "memcheck: ok $$name: 0 errors; lost: $${lost:-none possible, }exit $$st, $$took"
fi
endef
export MEMCHECK_RUN
.PHONY: memcheck
memcheck: deps-test build
	@command -v valgrind >/dev/null || { echo "memcheck: valgrind is not installed (scripts/install-deps.sh)"; exit 1; }
	@rm -rf $(MEMCHECK_DIR) && mkdir -p $(MEMCHECK_DIR)
	@cd $(MEMCHECK_DIR) && bin=$(abspath $(BUILD))/stickslip src=$(CURDIR) && t0=$$(date +%s) && \
	for t in $(abspath $(BUILD))/tests/test_*; do \
	    [ -f "$$t" ] && [ -x "$$t" ] || continue; n=$$(basename $$t); \
	    case " $(MEMCHECK_SKIP) " in *" $$n "*) echo "memcheck: $$n left out (MEMCHECK_SKIP)" >&2; continue;; esac; \
	    s=$$(date +%s%N); $$t >/dev/null 2>&1; d=$$(( $$(date +%s%N) - s )); \
	    if [ $$n = test_format ]; then echo "$$d $$n any $$t"; else echo "$$d $$n 0 $$t"; fi; \
	done | sort -rn | cut -d " " -f 2- >runs && \
	$$bin simulate --duration 20 -o input.csv && $$bin simulate --case 4 -o input4.csv || exit 1; \
	{ echo "cli-study 0 $$bin study -o study"; \
	  echo "cli-cycle 0 $$bin cycle --json -c $$src/examples/lumped.ini"; \
	  echo "cli-critical 0 $$bin critical -s damping.model=kelvin-voigt"; \
	  echo "cli-critical-param 0 $$bin critical --param section.1.length --json"; \
	  echo "cli-simulate 0 $$bin simulate -o sim.csv"; \
	  echo "cli-simulate-cycles 0 $$bin simulate --cycles 3 --start rest -o sim-rest.csv"; \
	  echo "cli-map 0 $$bin map --x friction.mu_s=0.5:1:20 --y drive.rpm=20:200:15 -o map.csv --image map.png --quiet"; \
	  echo "cli-plot-png 0 $$bin plot --what phase -o phase.png"; \
	  echo "cli-plot-csv 0 $$bin plot --what velocity input.csv input4.csv -o velocity.svg"; \
	  echo "cli-bad-config 2 $$bin params -c $$src/tests/bad_input/configs/random-bytes.bin"; \
	  echo "cli-bad-csv 2 $$bin plot $$src/tests/bad_input/csv/time-backwards.csv -o bad.svg"; \
	  echo "cli-sweep 0 $$bin sweep --param friction.mu_s=0.5:1:5 --param drive.rpm=40:120:3 --quiet -o sweep.csv"; \
	  echo "cli-ensemble 0 $$bin ensemble --vary friction.mu_s=uniform:0.5:1 --vary damping.ratio=normal:0.08:0.01 --samples 200 --quiet --json -o ensemble.csv"; \
	  echo "cli-fit 0 $$bin fit --data input.csv --fit friction.mu_k --window 10:20 --starts 2 -o fitted.ini --loop-image loop.png"; \
	  echo "cli-dev-full 1 $$bin simulate --duration 2 -o /dev/full"; \
	  echo "cli-lumped-cycle 0 $$bin cycle --model lumped --elements 10 --duration 20 --json"; \
	  echo "cli-lumped-pi 0 $$bin simulate --model lumped --elements 10 -s drive.mode=pi -s drive.inertia=500 --duration 5 -o lumped.csv"; \
	  echo "cli-lumped-nlc 0 $$bin cycle -c $$src/examples/navarro-lopez-cortes.ini --duration 60 --settle 30"; \
	  echo "cli-lumped-plot 0 $$bin plot --model lumped --elements 5 --what all -o lumped.svg"; \
	  echo "cli-dist-params 0 $$bin params --json -c $$src/examples/deviated-well.ini"; \
	  echo "cli-dist-simulate 0 $$bin simulate -c $$src/examples/deviated-well.ini -s string.cell_length=20 --duration 3 --dt 0.01 -o dist.csv --profile 1,2 --profile-output profile.csv"; \
	  echo "cli-dist-plot 0 $$bin plot -c $$src/examples/deviated-well.ini -s string.cell_length=20 --duration 3 --dt 0.01 --what depth-time -o depth-time.png"; } >>runs && \
	xargs -P $(MEMCHECK_JOBS) -L 1 sh -c "$$MEMCHECK_RUN" run <runs || exit 1; \
	echo "memcheck: $$(wc -l <runs) runs in $$(( $$(date +%s) - t0 )) s, $(MEMCHECK_JOBS) at a time; logs in $(MEMCHECK_DIR)"; \
	if ls *.fail >/dev/null 2>&1; then echo "memcheck: FAILED: $$(ls *.fail | sed 's/\.fail$$//' | tr '\n' ' ')"; exit 1; fi

# ThreadSanitizer (issue 5): test_threads (8 pthreads against one thread, bit
# for bit, over the whole library API) and a small `stickslip map`. libgomp is
# not built with TSan: its own synchronisation is invisible to TSan, so an
# OpenMP parallel region can report races that are not there. The map
# therefore runs with OMP_NUM_THREADS=1, a smoke test of the instrumented CLI;
# the library calls that map makes per cell from several threads (config
# copy, set, resolve, ss_cycle_analyse) are raced for real by test_threads.
TSAN_RUN = TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
.PHONY: tsan
tsan: deps-test
	cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTICKSLIP_WERROR=ON \
	    -DCMAKE_C_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" \
	    -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread >/dev/null
	cmake --build build-tsan -j 2 --target test_threads stickslip
	$(TSAN_RUN) ./build-tsan/tests/test_threads
	$(TSAN_RUN) OMP_NUM_THREADS=1 ./build-tsan/stickslip map --x friction.mu_s=0.5:1:20 \
	    --y drive.rpm=20:200:15 --quiet -o build-tsan/map.csv </dev/null
