# Build everything into build/. Override compilers and optimisation from the command
# line: make CXX=clang++ CC=clang OPT=-O3 BUILD=build-clang
CXX   ?= g++
CC    ?= cc
OPT   ?= -O2
BUILD ?= build
EXTRA ?=

# Flags that are part of the product (not overridable): no FMA contraction, no
# fast-math, IEEE sqrt inline (no errno, so no libm call), freestanding kernel.
# -fno-tree-slp-vectorize: GCC 12's SLP vectorizer fuses a multiply and an add/sub
# pair into vfmsubadd (an FMA) even under -ffp-contract=off whenever the target has
# FMA (-march=native): results then differ. Without it they are bit-identical, and the
# baseline build is no slower (measured: 0.6% fewer instructions).
FP_FLAGS     := -ffp-contract=off -fno-math-errno -fno-tree-slp-vectorize
WARN         := -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion
KERNEL_FLAGS := -std=c++17 -ffreestanding -fno-exceptions -fno-rtti -fno-asynchronous-unwind-tables \
                -fno-threadsafe-statics -nostdinc++ $(FP_FLAGS) $(WARN) $(OPT) $(EXTRA) -Ikernel -Ikernel/include
HOST_FLAGS   := -std=c++17 $(FP_FLAGS) -Wall -Wextra $(OPT) $(EXTRA) -Ikernel/include
C_FLAGS      := -std=c99 -pedantic -Wall -Wextra $(OPT) $(EXTRA) -Ikernel/include

KERNEL_SRC := $(wildcard kernel/*.cpp)
KERNEL_HDR := $(wildcard kernel/*.h kernel/include/*.h)
KERNEL_OBJ := $(patsubst kernel/%.cpp,$(BUILD)/kernel/%.o,$(KERNEL_SRC))
LIB        := $(BUILD)/libdem.a

HOST_SRC  := $(wildcard port/host/*.cpp)
HOST_HDR  := $(wildcard port/host/*.h)
HOST_OBJ  := $(patsubst port/host/%.cpp,$(BUILD)/host/%.o,$(HOST_SRC))
# The named experiments (demsim run exp=NAME), embedded in demsim as a generated string table.
EXP_FILES := $(sort $(wildcard port/host/experiments/*.exp))
EXP_GEN   := $(BUILD)/host/experiments_gen.cpp
HOST_OBJ  += $(BUILD)/host/experiments_gen.o
DEMSIM    := $(BUILD)/demsim

TEST_SRC  := $(wildcard host_tests/*.cpp)
TEST_HDR  := $(wildcard host_tests/*.h)
TEST_OBJ  := $(patsubst host_tests/%.cpp,$(BUILD)/tests/%.o,$(TEST_SRC))
TESTS     := $(BUILD)/host_tests

BENCH_SRC := $(wildcard tools/bench/*.cpp)
BENCH     := $(BUILD)/bench

# The shared library for other languages (Python: python/demkernel); the freestanding
# archive stays the primary artefact. Position-independent objects of their own.
PIC_OBJ   := $(patsubst kernel/%.cpp,$(BUILD)/kernel-pic/%.o,$(KERNEL_SRC))
SHLIB     := $(BUILD)/libdem.so
ABI_LAYOUT := $(BUILD)/abi_layout

VERSION   := 1.0.0
PREFIX    ?= /usr/local
DESTDIR   ?=
PYTHONDIR ?= $(PREFIX)/lib/python3/dist-packages

CEXAMPLE  := $(BUILD)/c_example
CTINY     := $(BUILD)/c_tiny

# A built program as a command: ./build/demsim, or /abs/demsim when BUILD is absolute.
exe = $(if $(filter /%,$(1)),$(1),./$(1))

# The default goal is the build (all, below), never install.
.DEFAULT_GOAL := all

.PHONY: install uninstall print-pythondir
# make install PREFIX=... [DESTDIR=...]: the archive and the shared library, the
# headers, demsim, pkg-config's demkernel.pc, CMake's demkernel package, the Python
# package (PYTHONDIR) and the named experiments.
install: $(LIB) $(SHLIB) $(DEMSIM)
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/lib/cmake/demkernel $(DESTDIR)$(PREFIX)/include \
	  $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PYTHONDIR)/demkernel $(DESTDIR)$(PREFIX)/share/demkernel/experiments
	install -m 644 $(LIB) $(SHLIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 kernel/include/dem.h kernel/include/dem_config.h $(DESTDIR)$(PREFIX)/include/
	install -m 755 $(DEMSIM) $(DESTDIR)$(PREFIX)/bin/
	sed 's|@PREFIX@|$(PREFIX)|; s|@VERSION@|$(VERSION)|' tools/install/demkernel.pc.in >$(DESTDIR)$(PREFIX)/lib/pkgconfig/demkernel.pc
	sed 's|@VERSION@|$(VERSION)|' tools/install/demkernelConfig.cmake.in >$(DESTDIR)$(PREFIX)/lib/cmake/demkernel/demkernelConfig.cmake
	sed 's|@VERSION@|$(VERSION)|' tools/install/demkernelConfigVersion.cmake.in \
	  >$(DESTDIR)$(PREFIX)/lib/cmake/demkernel/demkernelConfigVersion.cmake
	install -m 644 python/demkernel/__init__.py python/demkernel/_abi.py $(DESTDIR)$(PYTHONDIR)/demkernel/
	printf 'LIBDIR = "%s"\nEXPDIR = "%s"\n' "$(PREFIX)/lib" "$(PREFIX)/share/demkernel/experiments" \
	  >$(DESTDIR)$(PYTHONDIR)/demkernel/_paths.py
	install -m 644 $(EXP_FILES) $(DESTDIR)$(PREFIX)/share/demkernel/experiments/

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/lib/libdem.a $(DESTDIR)$(PREFIX)/lib/libdem.so $(DESTDIR)$(PREFIX)/include/dem.h \
	  $(DESTDIR)$(PREFIX)/include/dem_config.h $(DESTDIR)$(PREFIX)/bin/demsim $(DESTDIR)$(PREFIX)/lib/pkgconfig/demkernel.pc
	rm -rf $(DESTDIR)$(PREFIX)/lib/cmake/demkernel $(DESTDIR)$(PYTHONDIR)/demkernel $(DESTDIR)$(PREFIX)/share/demkernel

print-pythondir:
	@echo $(DESTDIR)$(PYTHONDIR)

.PHONY: all run test check-freestanding c-example bench clean help deps compare-lammps
all: $(LIB) $(SHLIB) $(DEMSIM) $(TESTS) $(CEXAMPLE) $(CTINY)

help:
	@echo "make            build everything into $(BUILD)/"
	@echo "make run        build and run the paper's default case (CSV on stdout)"
	@echo "make test       build and run every test and check"
	@echo "make sanitize   the tests of make test under ASan and UBSan, built into build-san/"
	@echo "make bench      Google Benchmark: time per step for 60 .. 1e5 discs"
	@echo "make soak       a 1e7-step run killed (SIGKILL, SIGTERM) and resumed ten times: the files byte-identical"
	@echo "make fuzz       libFuzzer targets (snapshots, init CSV, keys, .exp, checkpoints), FUZZ_SECONDS each (60)"
	@echo "make deps       install the optional tools with apt-get (LAMMPS, MPI, gnuplot, pkg-config, cmake, numpy, matplotlib, VTK, xvfb, armhf and arm-none-eabi compilers, QEMU)"
	@echo "make figures    run the paper's experiments, the polydisperse and spring-slider examples, draw the figures into $(BUILD)/figures/ (gnuplot)"
	@echo "make regime-map seeds x U x friction law: which reading of eq (9) gives which regime (docs/regime_map.csv, about a minute)"
	@echo "make compare-lammps  side-by-side check of the contact law against LAMMPS"
	@echo "make lammps-export   the exported LAMMPS deck against demsim, and a million discs under mpirun"
	@echo "make bench-vs-lammps demsim's kernel against LAMMPS on one core: tools/bench/results/vs_lammps_*"
	@echo "make bench-threads  dem_step against 1 and 2 threads (same bits): 1e4, 1e5, 1e6 discs"
	@echo "make cross      the goldens on armhf, aarch64, riscv64, i686 under QEMU (make deps, make deps-cross)"
	@echo "make cortex-m   the fixed golden on a bare-metal Cortex-M3 in qemu-system-arm"

$(BUILD)/kernel/%.o: kernel/%.cpp $(KERNEL_HDR) Makefile
	@mkdir -p $(dir $@)
	$(CXX) $(KERNEL_FLAGS) -c $< -o $@

$(LIB): $(KERNEL_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/kernel-pic/%.o: kernel/%.cpp $(KERNEL_HDR) Makefile
	@mkdir -p $(dir $@)
	$(CXX) $(KERNEL_FLAGS) -fPIC -c $< -o $@

# Linked by the C driver: libc only (memcpy, memset, memmove); only dem_* exported.
$(SHLIB): $(PIC_OBJ) tools/install/libdem.map
	$(CC) $(OPT) -shared -Wl,--version-script=tools/install/libdem.map -Wl,-soname,libdem.so $(PIC_OBJ) -o $@

# sizeof and offsetof of every public struct, for the Python mirror's test.
$(ABI_LAYOUT): host_tests/abi_layout.c kernel/include/dem.h kernel/include/dem_config.h
	@mkdir -p $(dir $@)
	$(CC) $(C_FLAGS) $< -o $@

$(BUILD)/host/%.o: port/host/%.cpp $(HOST_HDR) $(KERNEL_HDR) Makefile
	@mkdir -p $(dir $@)
	$(CXX) $(HOST_FLAGS) -c $< -o $@

# Regenerated on every make (cheap), replaced only when its text changes: an added,
# edited or removed .exp file rebuilds demsim, nothing else does.
.PHONY: embed-experiments-always
$(EXP_GEN): embed-experiments-always
	@mkdir -p $(dir $@)
	@sh port/host/experiments/embed.sh $(EXP_FILES) >$@.tmp && \
	 if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi

$(BUILD)/host/experiments_gen.o: $(EXP_GEN) port/host/exp_file.h Makefile
	$(CXX) $(HOST_FLAGS) -Iport/host -c $< -o $@

$(DEMSIM): $(HOST_OBJ) $(LIB)
	$(CXX) $(HOST_FLAGS) $^ -pthread -o $@

# Some tests include the port's header-only analysis code (analyze_*.h, lyapunov.h).
$(BUILD)/tests/%.o: host_tests/%.cpp $(TEST_HDR) $(KERNEL_HDR) $(HOST_HDR) Makefile
	@mkdir -p $(dir $@)
	$(CXX) $(HOST_FLAGS) -Ikernel -Ihost_tests -Iport/host -c $< -o $@

# test_threads runs the port's executor (port/host/step_threads.cpp).
$(TESTS): $(TEST_OBJ) $(BUILD)/host/step_threads.o $(LIB)
	$(CXX) $(HOST_FLAGS) $^ -lgtest -lgtest_main -pthread -o $@

$(CEXAMPLE): port/c_example/main.c kernel/include/dem.h kernel/include/dem_config.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(C_FLAGS) port/c_example/main.c $(LIB) -lstdc++ -o $@

# A 64-disc world in a static DEM_WORLD_BYTES buffer, from dem.h alone.
$(CTINY): port/c_tiny/main.c kernel/include/dem.h kernel/include/dem_config.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(C_FLAGS) port/c_tiny/main.c $(LIB) -lstdc++ -o $@

$(BENCH): $(BENCH_SRC) port/host/step_threads.cpp port/host/step_threads.h $(LIB) $(KERNEL_HDR)
	@mkdir -p $(dir $@)
	$(CXX) $(HOST_FLAGS) -Ikernel -Iport/host $(BENCH_SRC) port/host/step_threads.cpp $(LIB) -lbenchmark -pthread -o $@

# Only the CSV on stdout (make run > out.csv is a CSV): the build talks on stderr.
run:
	@$(MAKE) --no-print-directory $(DEMSIM) >&2
	@$(call exe,$(DEMSIM)) run

# The kernel may call nothing outside itself but memcpy, memset and memmove.
check-freestanding: $(LIB)
	@nm -g --defined-only $(LIB) | awk 'NF==3{print $$3}' | sort -u > $(BUILD)/kernel/defined.txt; \
	bad=$$(nm -u $(LIB) | awk 'NF>=2{print $$NF}' | sort -u | grep -vxF -f $(BUILD)/kernel/defined.txt \
	      | grep -vxE 'memcpy|memset|memmove|_GLOBAL_OFFSET_TABLE_' || true); \
	if [ -n "$$bad" ]; then echo "check-freestanding: FAILED, the kernel calls:" $$bad; exit 1; fi; \
	echo "check-freestanding: ok (nm -u $(LIB): nothing outside the kernel but memcpy/memset/memmove)"

c-example: $(CEXAMPLE)
	$(call exe,$(CEXAMPLE))

test: $(LIB) $(SHLIB) $(ABI_LAYOUT) $(TESTS) $(CEXAMPLE) $(CTINY) $(DEMSIM)
	$(MAKE) --no-print-directory check-freestanding
	$(MAKE) --no-print-directory test-suites

# Every test of make test but the symbol check (make sanitize runs these too). Under the
# sanitizers without the shared library: its users (the Python and install tests) do not
# run there, and its position-independent kernel was a second build of the whole kernel.
test-suites: $(TESTS) $(CEXAMPLE) $(CTINY) $(DEMSIM) $(if $(findstring -fsanitize,$(OPT)),,$(SHLIB) $(ABI_LAYOUT))
	$(call exe,$(CEXAMPLE)) host_tests/golden/paper_u5.txt 5
	$(call exe,$(CEXAMPLE)) host_tests/golden/paper_fixed_u005.txt 0.05 fixed
	$(call exe,$(CEXAMPLE)) host_tests/golden/paper_rate_capped_u005.txt 0.05 double rate_capped
	$(call exe,$(CTINY)) host_tests/golden/paper_u5.txt 5
	$(call exe,$(CTINY)) host_tests/golden/paper_fixed_u005.txt 0.05 fixed
	$(call exe,$(CTINY)) host_tests/golden/paper_fixed_u005.txt 0.05 fixed joined
	$(call exe,$(TESTS)) --gtest_brief=1
	bash host_tests/cli_test.sh $(call exe,$(DEMSIM))
	bash host_tests/cli_exp_test.sh $(call exe,$(DEMSIM))
	bash host_tests/cli_lyapunov_test.sh $(call exe,$(DEMSIM))
	bash host_tests/cli_hardening_test.sh $(call exe,$(DEMSIM))
	bash host_tests/cli_tools_test.sh $(call exe,$(DEMSIM))
	$(if $(findstring -fsanitize,$(OPT)),@echo "python and install tests: not under the sanitizers (an instrumented libdem.so needs their runtime preloaded)",DEMKERNEL_LIB=$(abspath $(SHLIB)) DEM_ABI_LAYOUT=$(abspath $(ABI_LAYOUT)) DEMSIM=$(abspath $(DEMSIM)) PYTHONPATH=python /usr/bin/python3 -m unittest discover -s host_tests -p "test_*.py")
	$(if $(findstring -fsanitize,$(OPT)),,bash tools/install/test_install.sh $(BUILD))
	$(if $(findstring -fsanitize,$(OPT)),,/usr/bin/python3 tools/lammps_export/check.py --demsim $(call exe,$(DEMSIM)) --work $(BUILD)/lammps_export)
	$(if $(findstring -fsanitize,$(OPT)),,/usr/bin/python3 tools/lammps_export/check.py --demsim $(call exe,$(DEMSIM)) --work $(BUILD)/lammps_export_lattice --lattice 10000)

# AddressSanitizer and UndefinedBehaviorSanitizer over the tests of make test: the kernel
# (instrumented too), demsim, the C example and the tests built into build-san/, any
# report fatal. Not check-freestanding: the sanitizer runtimes are outside the kernel.
# Distinct exit codes, so a report cannot pass for a test's expected exit 1 or 2;
# verify_asan_link_order=0 for the test that preloads a library setting FTZ/DAZ.
# With make tsan before it: 14.5 minutes from clean folders on 2 cores (docs/tests.md).
# -g1: line tables and function names, what the sanitizers' stack traces print. With -g,
# GCC tracked every variable of the AVX-512 lane functions: pair_pass_avx512.cpp took
# 1,018 s to compile (347 s with -g1), the longest step of CI.
SAN_OPT := -O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
.PHONY: sanitize test-suites
sanitize: tsan
	ASAN_OPTIONS=exitcode=86:verify_asan_link_order=0:detect_leaks=1 \
	UBSAN_OPTIONS=exitcode=87:print_stacktrace=1 \
	$(MAKE) --no-print-directory BUILD=build-san OPT="$(SAN_OPT)" test-suites

# ThreadSanitizer on the threaded step (dem_step_parallel and port/host/step_threads.*):
# any data race between a stage's chunks, or between the pool's threads, fails.
TSAN_OPT := -O1 -g -fno-omit-frame-pointer -fsanitize=thread
.PHONY: tsan
tsan:
	$(MAKE) --no-print-directory BUILD=build-tsan OPT="$(TSAN_OPT)" build-tsan/host_tests
	TSAN_OPTIONS=halt_on_error=1:exitcode=88 ./build-tsan/host_tests --gtest_brief=1 --gtest_filter='Threads.*'

# libFuzzer targets (clang, ASan + UBSan, the kernel instrumented too) built into
# build-fuzz/, each run FUZZ_SECONDS from the seeds of tools/fuzz/corpus/ (tools/fuzz/run.sh);
# any crash, sanitizer report or broken promise fails. Seeds: tools/fuzz/seeds.sh.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := snapshot_raw snapshot_payload init_csv keys exp checkpoint
# No AVX-512 units (-DDEM_PAIR_AVX512=0: worlds take the AVX2 lanes, the same bits). The
# targets fuzz the inputs, and instrumented for them the two AVX-512 units took clang
# 735 s to compile; make sanitize runs those lanes under ASan and UBSan (VectorLevels.*).
FUZZ_OPT     := -O1 -gline-tables-only -fno-omit-frame-pointer \
                -fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all \
                -DDEM_PAIR_AVX512=0
HOST_LIB_OBJ := $(filter-out $(BUILD)/host/main.o,$(HOST_OBJ))
.PHONY: fuzz fuzz-targets
$(BUILD)/fuzz/fuzz_%: tools/fuzz/fuzz_%.cpp tools/fuzz/fuzz_world.h $(HOST_LIB_OBJ) $(LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(HOST_FLAGS) -fsanitize=fuzzer -Ikernel -Iport/host $< $(HOST_LIB_OBJ) $(LIB) -o $@
fuzz-targets: $(patsubst %,$(BUILD)/fuzz/fuzz_%,$(FUZZ_TARGETS))
fuzz:
	$(MAKE) --no-print-directory BUILD=build-fuzz CXX=clang++ CC=clang OPT="$(FUZZ_OPT)" fuzz-targets
	UBSAN_OPTIONS=print_stacktrace=1 bash tools/fuzz/run.sh build-fuzz $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# A frame of a ParaView series (vtk=DIR) rendered by VTK off screen (xvfb-run): the
# picture in docs/figures/vtk_frame.png.
.PHONY: frame-figure
frame-figure: $(DEMSIM)
	rm -rf $(BUILD)/frame && $(call exe,$(DEMSIM)) run exp=paper-u5 shear_time=1 output_every=1000 vtk=$(BUILD)/frame >/dev/null
	xvfb-run -a /usr/bin/python3 tools/frames/render_frame.py $(BUILD)/frame 5000 docs/figures/vtk_frame.png

# Kill and resume a long run ten times (tools/soak/soak.sh): not in CI, about two minutes.
.PHONY: soak
soak: $(DEMSIM)
	bash tools/soak/soak.sh $(call exe,$(DEMSIM)) $(BUILD)/soak

bench: $(BENCH)
	$(call exe,$(BENCH)) --benchmark_counters_tabular=true

# dem_step against dem_step_parallel on 1 and 2 threads, alternated in one process on the
# same snapshots (tools/bench/cg/cg_step.cpp "threads"; min of the repeats, the state
# hashes compared): the 1e4, 1e5 and 1e6 cases of make bench. The snapshots are prepared
# once into $(BUILD)/cgsnap (about 2 minutes, 280 MB).
CGSNAP := $(BUILD)/cgsnap
.PHONY: bench-threads
bench-threads: $(LIB)
	sh tools/bench/cg/build.sh $(BUILD)
	@mkdir -p $(CGSNAP)
	@test -f $(CGSNAP)/periodic_1e4.snap || $(BUILD)/cg_step prep $(CGSNAP)
	@test -f $(CGSNAP)/periodic_1e5_tiled9.snap || $(BUILD)/cg_step prep $(CGSNAP) 1e5
	@test -f $(CGSNAP)/lattice_1e6.snap || $(BUILD)/cg_step prep $(CGSNAP) 1e6
	$(BUILD)/cg_step threads $(CGSNAP)/periodic_1e4.snap 300 7 0 1 2
	$(BUILD)/cg_step threads $(CGSNAP)/periodic_1e5_tiled9.snap 100 5 0 1 2
	$(BUILD)/cg_step threads $(CGSNAP)/lattice_1e6.snap 100 3 0 1 2

# demsim's kernel against LAMMPS on one core, side by side (tools/bench/vs_lammps.py):
# the paper's packing and lattices of 1e3-1e6 discs, min of 3 alternated repeats; the CSV
# and the figure into tools/bench/results/vs_lammps_<machine>.* (about a minute).
.PHONY: bench-vs-lammps
bench-vs-lammps: $(DEMSIM) $(SHLIB)
	DEMKERNEL_LIB=$(abspath $(SHLIB)) /usr/bin/python3 tools/bench/vs_lammps.py --demsim $(call exe,$(DEMSIM))

# Optional tools, not needed by make test (its checks that use them skip without them):
# LAMMPS and MPI (the export check, make compare-lammps, make bench-vs-lammps), gnuplot
# (make figures), pkg-config and cmake (the install check), numpy, matplotlib, VTK and
# xvfb (Python, frames), the armhf and arm-none-eabi compilers and QEMU (make cross,
# make cortex-m). Run as root (or: sudo make deps).
deps:
	apt-get update && apt-get install -y lammps openmpi-bin gnuplot-nox pkg-config cmake \
	  python3-numpy python3-matplotlib python3-vtk9 xvfb xauth g++-arm-linux-gnueabihf qemu-user \
	  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm

# The other cross compilers of make cross (aarch64, riscv64, i686; about 600 MB).
.PHONY: deps-cross
deps-cross:
	apt-get update && apt-get install -y g++-aarch64-linux-gnu g++-riscv64-linux-gnu g++-i686-linux-gnu qemu-user

# The kernel and the C example for other ISAs under QEMU user mode, every golden file
# (tools/cross/cross.sh; a target without its compiler is skipped): armhf, aarch64,
# riscv64, i686 (SSE2), i686-x87 (a control), then the Cortex-M3 (make cortex-m);
# CROSS_TARGETS=armhf for one target alone. About 80 s of build per target.
CROSS_TARGETS ?=
.PHONY: cross cortex-m
cross:
	bash tools/cross/cross.sh $(CROSS_TARGETS)
	$(if $(CROSS_TARGETS),,$(MAKE) --no-print-directory cortex-m)

# The bare-metal Cortex-M3 program alone (port/cortex_m: arm-none-eabi-gcc, newlib,
# qemu-system-arm's mps2-an385 with semihosting): the fixed golden file, code size, RAM.
cortex-m: tiny-check
	bash port/cortex_m/build.sh build-cortex-m --run

# The DEM_TINY kernel (kernel/world.h: fixed point and the paper's laws only, the
# Cortex-M's build) on the host: every other choice refused by name, the parallel step
# refused, and port/cortex_m/main.c (the Cortex-M3 program) reproducing paper_fixed_u5.
TINY_BUILD := build-tiny
.PHONY: tiny-check
tiny-check:
	$(MAKE) --no-print-directory BUILD=$(TINY_BUILD) OPT="-O2 -DDEM_TINY=1" $(TINY_BUILD)/libdem.a
	$(CC) $(C_FLAGS) port/cortex_m/tiny_check.c $(TINY_BUILD)/libdem.a -lstdc++ -o $(TINY_BUILD)/tiny_check
	./$(TINY_BUILD)/tiny_check
	bash port/cortex_m/golden_h.sh host_tests/golden/paper_fixed_u5.txt 5 >$(TINY_BUILD)/golden.h
	$(CC) $(C_FLAGS) -I$(TINY_BUILD) port/cortex_m/main.c $(TINY_BUILD)/libdem.a -lstdc++ -o $(TINY_BUILD)/cortex_m_host
	./$(TINY_BUILD)/cortex_m_host >$(TINY_BUILD)/cortex_m_host.log && tail -n 1 $(TINY_BUILD)/cortex_m_host.log

# The paper's figures (README "Reproducing the paper", docs/paper.md): runs the named
# experiments paper-u5, paper-u0.5, paper-u0.05 and poly-lognormal (with paper-u0.5 for
# 300 s beside it) and draws PNGs into $(BUILD)/figures/ with gnuplot
# (the numbers behind them in $(BUILD)/figures/summary.txt), copied to docs/figures/.
.PHONY: figures
figures: $(DEMSIM)
	bash tools/figures/figures.sh $(call exe,$(DEMSIM)) $(BUILD)/figures docs/figures

# The regime map (docs/paper.md "The regime map"): seeds 1-8 x 7 wall speeds x the four
# friction laws, 60 s of shear each, 2 processes (about a minute); the CSV and the figure
# into build/regime_map/, copied to docs/.
.PHONY: regime-map
regime-map: $(DEMSIM)
	bash tools/regime_map/regime_map.sh $(call exe,$(DEMSIM)) $(BUILD)/regime_map
	cp $(BUILD)/regime_map/regime_map.csv docs/regime_map.csv
	cp $(BUILD)/regime_map/summary.txt docs/regime_map.txt
	if [ -f $(BUILD)/regime_map/regime_map.png ]; then cp $(BUILD)/regime_map/regime_map.png docs/figures/regime_map.png; fi

compare-lammps: $(DEMSIM)
	bash tools/lammps_compare/run.sh

# The export for scale-out (docs/lammps.md): the paper's deck run by lmp serially and
# with mpirun -np 2 against demsim (also in make test), then a million-disc periodic
# lattice exported and run for 10 steps under mpirun -np 2 (about 10 s, 110 MB of files
# in $(BUILD)/lammps_export_1e6, removed after).
.PHONY: lammps-export
lammps-export: $(DEMSIM)
	/usr/bin/python3 tools/lammps_export/check.py --demsim $(call exe,$(DEMSIM)) --work $(BUILD)/lammps_export
	/usr/bin/python3 tools/lammps_export/check.py --demsim $(call exe,$(DEMSIM)) --work $(BUILD)/lammps_export_1e6 --lattice 1000000
	rm -rf $(BUILD)/lammps_export_1e6

# The determinism matrix (README "Determinism"): g++ and clang++ at several -O levels and
# a build with other capacities, each in build-det/<config>/, must reproduce the golden
# hashes of host_tests/golden/. 8.5 to 17 minutes on 2 cores (JOBS=2, the default).
.PHONY: determinism
determinism:
	bash tools/determinism.sh

clean:
	rm -rf $(BUILD)
