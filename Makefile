# mmsim — build, test, run. On a fresh Debian 12 machine, as root:
#   make run    install what is missing, build, serve the paper scenario
#   make test   install what is missing, build, run every test
SHELL := /bin/bash
CC ?= cc
BUILD ?= build
PORT ?= 8080
WARN := -std=c11 -Wall -Wextra -pedantic -Wmissing-prototypes -Werror
OPT ?= -O2 -g
PKGS := libwebsockets libcjson lapacke openblas
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
# only the unit tests use cmocka, so that `make run` needs no cmocka
TEST_PKGS := cmocka
TEST_CFLAGS = $(shell pkg-config --cflags $(TEST_PKGS) 2>/dev/null)
TEST_LIBS = $(shell pkg-config --libs $(TEST_PKGS) 2>/dev/null)
# Debian's SUNDIALS 6.4.1 ships no .pc file
# KLU (SuiteSparse) under sunlinsol_klu: the sparse solver of robots with lumped-mass cables
SUNDIALS_LIBS := -lsundials_ida -lsundials_nvecserial -lsundials_sunmatrixdense -lsundials_sunlinsoldense \
  -lsundials_sunmatrixsparse -lsundials_sunlinsolklu -lklu
# Open MPI: only server/mpi/ compiles against it, only the mmsim binary links it
MPI_CFLAGS = $(shell pkg-config --cflags ompi-c 2>/dev/null)
MPI_LIBS = $(shell pkg-config --libs ompi-c 2>/dev/null)
# GLPK (no .pc file either): the tension LP of spatial robots, server/sim/tension_lp.c
GLPK_LIBS := -lglpk
# NLopt (no .pc file used): the optimizer of mmsim tune, only server/cli/tune_opt.c includes it
NLOPT_LIBS := -lnlopt
# sunlinsol_klu.h includes <klu.h> from SuiteSparse's folder (libsuitesparse-dev; no .pc file)
KLU_CFLAGS := -I/usr/include/suitesparse
CFLAGS_ALL = $(WARN) $(OPT) -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Iserver $(KLU_CFLAGS) $(PKG_CFLAGS) $(EXTRA_CFLAGS)
# OpenBLAS's serial build (libopenblas0-serial), found first through the binary's RPATH (transitive,
# so LAPACKE's own liblapack/libblas come from it too): the pthread build that Debian selects starts
# a worker per core at load that spins ~0.1 s of CPU, and mmsim's matrices are too small for threads
BLAS_SERIAL := /usr/lib/$(shell gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)/openblas-serial
LDLIBS_ALL = $(SUNDIALS_LIBS) $(GLPK_LIBS) $(PKG_LIBS) -lm -Wl,--disable-new-dtags,-rpath,$(BLAS_SERIAL) $(EXTRA_LDFLAGS)

# Open MPI refuses to run as root (CI, containers) unless both switches are set; mpirun's
# --allow-run-as-root is the same. The tests of `mmsim sweep` and `make bench`/`make report`
# run mpirun, so export them when make runs as root.
ifeq ($(shell id -u),0)
export OMPI_ALLOW_RUN_AS_ROOT := 1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM := 1
endif

LAYERS := model sim codec room net
LIB_SRC := $(foreach l,$(LAYERS),$(wildcard server/$(l)/*.c))
CLI_SRC := $(wildcard server/cli/*.c)
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/%.o)
MPI_SRC := $(wildcard server/mpi/*.c)
MPI_OBJ := $(MPI_SRC:%.c=$(BUILD)/%.o)
# the paper's closed forms and planar resolvers: the tests' oracle, linked into the unit tests only
ORACLE_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(wildcard tests/oracle/*.c))
UNIT_SRC := $(wildcard tests/unit/test_*.c)
UNIT_BIN := $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/%)
BENCH_SRC := $(wildcard bench/bench_*.c)
BENCH_BIN := $(BENCH_SRC:bench/%.c=$(BUILD)/bench/%)
MMSIM := $(BUILD)/mmsim

.SECONDARY:
.PHONY: all deps build test unit integration integration-asan webtest screenshot bench run report sanitize fuzz fuzz-run check-layers clean

# libFuzzer targets (tests/fuzz/fuzz_*.c) over the model, sim, codec and room layers and the
# socket-free part of the net layer (net/wire.c), and the workspace grid's poses
# (cli/workspace_grid.c), built with clang; MMSIM_TREE is this tree (fuzz_room reads its scenarios)
FUZZ_SECONDS ?= 30
FUZZ_DIR := $(BUILD)/fuzz
FUZZ_LIB_SRC := $(foreach l,model sim codec room,$(wildcard server/$(l)/*.c)) server/net/wire.c server/cli/workspace_grid.c
FUZZ_FLAGS := -std=c11 -g -O1 -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined \
  -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Iserver
FUZZ_OBJ := $(FUZZ_LIB_SRC:%.c=$(FUZZ_DIR)/%.o)
FUZZ_BIN := $(patsubst tests/fuzz/%.c,$(FUZZ_DIR)/%,$(wildcard tests/fuzz/fuzz_*.c))
all: build

deps:
	@bash scripts/install-deps.sh

JOBS ?= $(shell nproc 2>/dev/null || echo 2)
build: deps
	@$(MAKE) --no-print-directory -j$(JOBS) check-layers $(MMSIM) $(UNIT_BIN)

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -MMD -MP -c $< -o $@

# the closed loop's kernels at -O3 (issue 20, speed: the loops over cables and rows vectorize and
# unroll; sqrt inline, without errno). The same numbers as at -O2: GCC keeps IEEE order without
# -ffast-math and contracts no a * b + c under -std=c11. An OPT given to make (ASan, sanitize)
# still applies to every file.
HOT_SRC := server/model/spatial_kin.c server/model/spatial_dyn.c server/sim/spatial_ctrl.c server/sim/spatial_sim.c \
  server/sim/spatial_sim_frame.c server/sim/spatial_lu.c server/sim/nvec_fast.c server/sim/spatial_move.c \
  server/sim/spatial_jac.c server/sim/disturbance.c
$(HOT_SRC:%.c=$(BUILD)/%.o): OPT += -O3 -fno-math-errno -funroll-loops

$(BUILD)/server/mpi/%.o: server/mpi/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(MPI_CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/libmmsim.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(MMSIM): $(CLI_OBJ) $(MPI_OBJ) $(BUILD)/libmmsim.a
	$(CC) $(OPT) $(EXTRA_CFLAGS) -o $@ $(CLI_OBJ) $(MPI_OBJ) $(BUILD)/libmmsim.a $(LDLIBS_ALL) $(NLOPT_LIBS) $(MPI_LIBS)

$(BUILD)/liboracle.a: $(ORACLE_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(ORACLE_OBJ): CFLAGS_ALL += -Itests

$(BUILD)/tests/%: tests/unit/%.c $(BUILD)/liboracle.a $(BUILD)/libmmsim.a $(wildcard tests/unit/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(TEST_CFLAGS) -Itests -Itests/unit -o $@ $< $(BUILD)/liboracle.a $(BUILD)/libmmsim.a $(LDLIBS_ALL) $(TEST_LIBS)

$(BUILD)/bench/%: bench/%.c $(wildcard bench/*.h) $(BUILD)/libmmsim.a
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Ibench -O3 -march=native -o $@ $< $(BUILD)/libmmsim.a $(LDLIBS_ALL)

# the pure model must not reach for I/O, the integrator, JSON or the network; each layer includes
# only the layers below it (model <- sim <- room <- net/cli, codec beside), and no header cycle
check-layers:
	@bad=$$(grep -lE '#include *<(stdio|sundials/|ida/|nvector/|cjson/|libwebsockets)' server/model/*.[ch] 2>/dev/null); \
	if [ -n "$$bad" ]; then echo "layer violation (model includes I/O, IDA, cJSON or lws): $$bad"; exit 1; fi; \
	bad=$$(grep -lE '#include *<(cjson/|libwebsockets)' server/sim/*.[ch] 2>/dev/null); \
	if [ -n "$$bad" ]; then echo "layer violation (sim includes cJSON or lws): $$bad"; exit 1; fi; \
	bad=$$(grep -lE '#include *<(libwebsockets|sundials/|ida/)' server/codec/*.[ch] 2>/dev/null); \
	if [ -n "$$bad" ]; then echo "layer violation (codec includes lws or IDA): $$bad"; exit 1; fi; \
	bad=$$(grep -lE '#include *<mpi\.h>' $$(find server -name '*.[ch]' -not -path 'server/mpi/*') 2>/dev/null); \
	if [ -n "$$bad" ]; then echo "layer violation (MPI outside server/mpi): $$bad"; exit 1; fi; \
	bad=$$(grep -lE '#include *"mpi/' $$(find server -name '*.[ch]' -not -path 'server/mpi/*' -not -name 'sweep_engine.[ch]' \
	  -not -name 'cli_sweep.c' -not -name 'cli_workspace.c' -not -name 'cli_tune.c') 2>/dev/null); \
	if [ -n "$$bad" ]; then echo "layer violation (only the sweep engine and its commands may call server/mpi): $$bad"; exit 1; fi; \
	bad=$$(grep -lE '#include *<nlopt\.h>' $$(find server -name '*.[ch]' -not -name 'tune_opt.c') 2>/dev/null); \
	if [ -n "$$bad" ]; then echo "layer violation (NLopt outside server/cli/tune_opt.c): $$bad"; exit 1; fi; \
	bad=$$(grep -lE '#include *<(libwebsockets|sundials/|ida/)' server/room/*.[ch] 2>/dev/null); \
	if [ -n "$$bad" ]; then echo "layer violation (room includes lws or IDA): $$bad"; exit 1; fi; \
	for spec in "model:model" "sim:model sim" "codec:model sim codec" "room:model sim codec room" \
	            "net:model sim codec room net" "mpi:mpi"; do \
	  layer=$${spec%%:*}; ok=" $${spec#*:} "; \
	  for f in server/$$layer/*.[ch]; do \
	    for d in $$(sed -n 's|^#include *"\([a-z]*\)/.*|\1|p' "$$f"); do \
	      case "$$ok" in *" $$d "*) ;; *) echo "layer violation ($$f includes $$d/; $$layer may include only$${ok% })"; exit 1;; esac; \
	    done; \
	  done; \
	done; \
	pairs=$$(for f in server/*/*.h; do h=$${f#server/}; echo "$$h $$h"; \
	  sed -n 's|^#include *"\([a-z]*/[a-z_0-9]*\.h\)".*|\1|p' "$$f" | while read -r d; do echo "$$h $$d"; done; done); \
	loop=$$(echo "$$pairs" | tsort 2>&1 >/dev/null) || { echo "include cycle among server/ headers: $$loop" | tr '\n' ' '; echo; exit 1; }

unit: build
	@fail=0; for t in $(UNIT_BIN); do echo "== $$t"; $$t || fail=1; done; exit $$fail

integration: build
	@bash tests/run-integration.sh $(MMSIM)

webtest: build
	@bash tests/run-web.sh $(MMSIM)

# the README's dashboard picture (docs/screenshot.png): the browser tests, then a picture of the
# paper run; on purpose only, `make test` writes no tracked file
screenshot: build
	@MMSIM_SCREENSHOT=$(CURDIR)/docs/screenshot.png bash tests/run-web.sh $(MMSIM)

# every test: unit, the unit tests again under ASan+UBSan, the fuzzers (TEST_FUZZ_SECONDS each:
# a smoke run from the seed corpora; `make fuzz` runs FUZZ_SECONDS), the real binary and
# server on loopback (release, then ASan+UBSan), the viewer in headless Chromium; the benches
# are compiled (not run: they print speeds, never assert them), so that `make bench` cannot rot
TEST_FUZZ_SECONDS ?= 10
test: build $(BENCH_BIN)
	@$(MAKE) --no-print-directory unit
	@$(MAKE) --no-print-directory sanitize
	@$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=$(TEST_FUZZ_SECONDS)
	@$(MAKE) --no-print-directory integration
	@$(MAKE) --no-print-directory integration-asan
	@$(MAKE) --no-print-directory webtest
	@echo "make test: all tests passed"

# OpenBLAS's worker thread spins on another core from the first LAPACK call (issue 20): CPU
# times count one core's work
bench: export OPENBLAS_NUM_THREADS ?= 1
bench: build $(BENCH_BIN)
	@for b in $(BENCH_BIN); do $$b || exit 1; done
	@bash bench/run-sweep-bench.sh $(MMSIM) $(BUILD)/bench/bench_sweep
	@bash bench/run-workspace-bench.sh $(MMSIM)
	@bash bench/run-tune-bench.sh $(MMSIM)
	@if [ -f bench/run-bench.sh ]; then bash bench/run-bench.sh $(MMSIM); fi
	@/usr/bin/python3 bench/churn.py $(MMSIM)

# builds only the server it runs (no unit tests, no cmocka)
run: deps
	@$(MAKE) --no-print-directory -j$(JOBS) check-layers $(MMSIM)
	$(MMSIM) serve --scenario scenarios/paper.json --bind 127.0.0.1 --port $(PORT)

report: build
	@bash scripts/report.sh $(MMSIM)

$(FUZZ_DIR)/%.o: %.c
	@mkdir -p $(dir $@)
	clang $(FUZZ_FLAGS) $(KLU_CFLAGS) $(PKG_CFLAGS) -MMD -MP -c $< -o $@

$(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_OBJ)
	clang $(FUZZ_FLAGS) -fsanitize=fuzzer -DMMSIM_TREE='"$(CURDIR)"' $(PKG_CFLAGS) -o $@ $< $(FUZZ_OBJ) $(SUNDIALS_LIBS) $(GLPK_LIBS) $(PKG_LIBS) -lm

# each target runs FUZZ_SECONDS from its seed corpus (copied, so the repo's corpus stays as is);
# a crash, leak, UB report or hang (> 5 s per input) fails the run
fuzz: deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(FUZZ_BIN)
	@$(MAKE) --no-print-directory fuzz-run

fuzz-run:
	@for b in $(FUZZ_BIN); do n=$${b##*/fuzz_}; work=$(FUZZ_DIR)/corpus-$$n; rm -rf $$work; mkdir -p $$work; \
	  cp tests/fuzz/corpus/$$n/* $$work/; echo "== fuzz $$n for $(FUZZ_SECONDS) s"; \
	  $$b -max_total_time=$(FUZZ_SECONDS) -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_DIR)/crash-$$n- $$work > $(FUZZ_DIR)/fuzz-$$n.log 2>&1 \
	    || { tail -40 $(FUZZ_DIR)/fuzz-$$n.log; echo "fuzz $$n: FAILED"; exit 1; }; \
	  grep -E "stat::number_of_executed_units|Done" $(FUZZ_DIR)/fuzz-$$n.log | tail -2; done

ASAN_MAKE = $(MAKE) --no-print-directory BUILD=build/asan OPT="-O1 -g -fno-omit-frame-pointer" \
  EXTRA_CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
sanitize: deps
	@$(ASAN_MAKE) unit

# the integration suite against a binary built with ASan + UBSan: a report on the server's
# stderr fails the test that started it (tests/integration/mmsim_harness.py). Left out: the
# packaging test (about the release binary's libraries) and the tests whose claims are rates
# and real-time factors of the release build (stream, load, afap, commands, budget: a sanitized
# binary is 2-3 times slower, and these fail under load without any memory error), and the
# sweeps and tunes under mpirun (LeakSanitizer counts Open MPI's allocations as leaks, so every rank exits
# 1; with detect_leaks=0 it passes). A small quarantine of freed memory keeps the RSS checks
# meaningful (ASan's default holds 256 MB); tests/lsan.supp names the leaks that are
# libwebsockets' own.
ASAN_SKIP := test_dockerfile.sh test_server_load.py test_server_stream.py test_server_afap.py \
  test_server_commands.py test_server_budget.py test_cli_sweep.sh test_cli_sweep_spatial.sh test_cli_workspace_mpi.sh \
  test_cli_tune.sh
integration-asan: deps
	@$(ASAN_MAKE) build
	@ASAN_OPTIONS="quarantine_size_mb=1:thread_local_quarantine_size_kb=64$${ASAN_OPTIONS:+:$$ASAN_OPTIONS}" \
	  LSAN_OPTIONS="suppressions=$(CURDIR)/tests/lsan.supp$${LSAN_OPTIONS:+:$$LSAN_OPTIONS}" \
	  SKIP="$(ASAN_SKIP)" bash tests/run-integration.sh build/asan/mmsim

clean:
	rm -rf $(BUILD) build

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(MPI_OBJ:.o=.d) $(FUZZ_OBJ:.o=.d)
