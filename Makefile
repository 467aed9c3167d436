# cvtbench — see README.md. `make run` and `make test` are all a newcomer needs.
#
# Sources are discovered: every src/*.c but main.c goes into build/libcvtbench.a,
# every tests/unit/test_*.c becomes a cmocka binary, every tests/shell/*.sh a
# shell test. Adding a module or a test needs no change here.

PREFIX ?= /usr/local
DESTDIR ?=
BUILD ?= build

CC ?= cc
CSTD = -std=c11 -D_POSIX_C_SOURCE=200809L
WARN = -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes
OPT ?= -O2 -g
CFLAGS ?=
CPPFLAGS += -Iinclude $(shell pkg-config --cflags ncursesw 2>/dev/null)
ALL_CFLAGS = $(CSTD) $(WARN) $(OPT) $(CFLAGS) -MMD -MP
SAN ?=
LDLIBS_CORE = -lsundials_cvode -lm
LDLIBS_FRONT = $(shell pkg-config --libs ncursesw 2>/dev/null || echo -lncursesw) -lreadline -lfftw3
LDLIBS = $(LDLIBS_FRONT) $(LDLIBS_CORE)

VERSION := $(shell cat VERSION 2>/dev/null || echo 0.0.0)
CPPFLAGS += -DCVT_VERSION='"$(VERSION)"'

LIB_SRC := $(filter-out src/main.c,$(wildcard src/*.c))
LIB_OBJ := $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
MAIN_OBJ := $(BUILD)/obj/main.o
UNIT_SRC := $(wildcard tests/unit/test_*.c)
UNIT_BIN := $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/%)
BIN := $(BUILD)/cvtbench

.PHONY: all deps run test asan bench install uninstall clean check-build

all: deps $(BIN)

# Installs the Debian packages the build needs, but only when something is
# missing; a machine that has them is never touched.
deps:
	@./tests/deps.sh

$(BUILD)/obj/%.o: src/%.c | $(BUILD)/obj
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(SAN) -c -o $@ $<

$(BUILD)/libcvtbench.a: $(LIB_OBJ)
	$(AR) rcs $@ $^

$(BIN): $(MAIN_OBJ) $(BUILD)/libcvtbench.a
	$(CC) $(ALL_CFLAGS) $(SAN) -o $@ $^ $(LDFLAGS) $(LDLIBS)

$(BUILD)/tests/%: tests/unit/%.c $(BUILD)/libcvtbench.a | $(BUILD)/tests
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(SAN) -o $@ $< $(BUILD)/libcvtbench.a $(LDFLAGS) -lcmocka $(LDLIBS)

$(BUILD)/obj $(BUILD)/tests:
	mkdir -p $@

run: all
	$(BIN) tui scenarios/default.scn

test: all $(UNIT_BIN)
	@BUILD=$(BUILD) ./tests/run.sh

# The whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer,
# in a build tree of its own.
asan: deps
	$(MAKE) test BUILD=build-asan OPT='-O1 -g -fno-omit-frame-pointer' \
		SAN='-fsanitize=address,undefined -fno-sanitize-recover=all'

bench: all $(BUILD)/bench_run
	@BUILD=$(BUILD) ./tests/bench.sh

$(BUILD)/bench_run: tests/bench/bench_run.c $(BUILD)/libcvtbench.a
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -o $@ $< $(BUILD)/libcvtbench.a $(LDFLAGS) $(LDLIBS)

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1 $(DESTDIR)$(PREFIX)/share/man/man5
	install -m 755 $(BIN) $(DESTDIR)$(PREFIX)/bin/cvtbench
	install -m 644 man/cvtbench.1 $(DESTDIR)$(PREFIX)/share/man/man1/
	install -m 644 man/cvtbench-scenario.5 $(DESTDIR)$(PREFIX)/share/man/man5/

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/cvtbench $(DESTDIR)$(PREFIX)/share/man/man1/cvtbench.1 \
		$(DESTDIR)$(PREFIX)/share/man/man5/cvtbench-scenario.5

# Fuzzes the command language with libFuzzer (clang): `make fuzz`, a bounded
# run of FUZZ_RUNS inputs (or FUZZ_TIME seconds), seeded with tests/fuzz/corpus
# and scenarios/; new inputs go to build-fuzz/corpus, crashes to build-fuzz/.
FUZZ_CC ?= clang
FUZZ_RUNS ?= 20000
FUZZ_TIME ?= 120
FUZZ_SAN = -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
.PHONY: fuzz
fuzz: deps
	mkdir -p build-fuzz/corpus
	$(FUZZ_CC) $(CPPFLAGS) $(CSTD) -O1 -g $(FUZZ_SAN) -o build-fuzz/fuzz_scenario \
		tests/fuzz/fuzz_scenario.c $(LIB_SRC) $(LDLIBS)
	cd build-fuzz && ./fuzz_scenario -runs=$(FUZZ_RUNS) -max_total_time=$(FUZZ_TIME) \
		-max_len=8192 -print_final_stats=1 corpus ../tests/fuzz/corpus ../scenarios

# Long runs (issue 6, tests/soak.sh): a simulated day headless, the parameter
# corners at full scale, a long fuzz run (SOAK_FUZZ_RUNS, at most
# SOAK_FUZZ_TIME seconds; 0 runs skips it), then every tests/soak-*.sh.
# SOAK_PARTS picks some of them. About half an hour on 2 cores; prints the
# figures.
SOAK_FUZZ_RUNS ?= 1000000
SOAK_FUZZ_TIME ?= 3600
SOAK_PARTS ?= day corners fuzz scripts
.PHONY: soak
soak: all
	@BUILD=$(BUILD) MAKE='$(MAKE)' SOAK_FUZZ_RUNS=$(SOAK_FUZZ_RUNS) SOAK_FUZZ_TIME=$(SOAK_FUZZ_TIME) \
		SOAK_PARTS='$(SOAK_PARTS)' ./tests/soak.sh

clean:
	rm -rf build build-asan build-fuzz

-include $(LIB_OBJ:.o=.d) $(MAIN_OBJ:.o=.d) $(UNIT_BIN:=.d)

# ---- figures: the study's figure set (man cvtbench, ANALYSIS), into figures/ ----
# Every figure is one `cvtbench plot` of the shipped scenarios (or of a sweep's
# or a spectrum's CSV, made first in $(FIG_DATA)). Needs gnuplot. FIG_DIR=DIR
# writes them elsewhere (the test suite does).
FIG_DIR ?= figures
FIG_DATA = $(BUILD)/figure-data
FIG_RATES = $(sort $(wildcard scenarios/ratio-rates/*.scn))
FIG_LOADS = scenarios/loads/smooth.scn scenarios/loads/rough.scn scenarios/loads/irregular.scn
FIG_PLOT = $(BIN) plot
.PHONY: figures
figures: all
	@mkdir -p $(FIG_DIR) $(FIG_DATA)
	$(FIG_PLOT) scenarios/default.scn --channel ratio --title 'Speed ratio' -o $(FIG_DIR)/ratio.png
	$(FIG_PLOT) scenarios/default.scn --channel delta_deg --vs ratio --title 'Belt inclination against speed ratio' -o $(FIG_DIR)/delta-vs-ratio.png
	$(FIG_PLOT) $(FIG_RATES) --channel rp,rs --title 'Pitch radii, four ratio rates' -o $(FIG_DIR)/radii.png
	$(FIG_PLOT) scenarios/default.scn --channel rp_dot,rs_dot --title 'Radius rates' -o $(FIG_DIR)/radius-rates.png
	$(FIG_PLOT) scenarios/default.scn --channel vax_p,vax_s --title 'Axial sheave speeds' -o $(FIG_DIR)/axial-speeds.png
	$(FIG_PLOT) $(FIG_RATES) --channel n_p_rpm --title 'Primary speed, four ratio rates' -o $(FIG_DIR)/primary-rpm.png
	$(FIG_PLOT) $(FIG_RATES) --channel v_kmh --title 'Velocity, four ratio rates' -o $(FIG_DIR)/velocity.png
	$(FIG_PLOT) $(FIG_RATES) --channel torque --title 'Wheel-shaft torque, four ratio rates' -o $(FIG_DIR)/torque.png
	$(FIG_PLOT) $(FIG_RATES) --channel twist --title 'Twist, four ratio rates' -o $(FIG_DIR)/twist.png
	for ct in 5 10 15 20; do \
		$(BIN) sweep --vary ct=$$ct --vary rate=0.06:0.5:0.01 --metric peak_twist --set t_end=6 \
			> $(FIG_DATA)/ct-$$ct.csv || exit 1; \
	done
	$(FIG_PLOT) $(FIG_DATA)/ct-5.csv $(FIG_DATA)/ct-10.csv $(FIG_DATA)/ct-15.csv $(FIG_DATA)/ct-20.csv \
		--channel peak_twist --vs rate --title 'Peak twist against ratio rate (ct in N*m*s/rad)' -o $(FIG_DIR)/peak-twist-vs-rate.png
	$(FIG_PLOT) $(FIG_LOADS) --channel torque_load --every 0.002 --title 'Road load torque, three load cases' -o $(FIG_DIR)/road-load.png
	$(FIG_PLOT) $(FIG_LOADS) --channel torque --every 0.002 --title 'Wheel-shaft torque, three load cases' -o $(FIG_DIR)/wheel-torque-loads.png
	$(FIG_PLOT) scenarios/accel-decel.scn --channel v_kmh --title 'Velocity, acceleration then deceleration' -o $(FIG_DIR)/accel-decel-velocity.png
	$(BIN) spectrum scenarios/default.scn --channel twist > $(FIG_DATA)/acceleration.csv
	$(BIN) spectrum scenarios/accel-decel.scn --channel twist > $(FIG_DATA)/acceleration-deceleration.csv
	$(FIG_PLOT) $(FIG_DATA)/acceleration.csv $(FIG_DATA)/acceleration-deceleration.csv \
		--channel amplitude --vs freq_hz --xrange 0:6 --title 'Twist spectrum, amplitude in rad (Hann window)' -o $(FIG_DIR)/twist-spectrum.png
