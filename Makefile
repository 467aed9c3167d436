# cvtbench — see README.md. `make run` and `make test` are all a newcomer needs.
#
# Sources are discovered by layer (README, Layout): src/core/*.c builds
# build/libcvtcore.a, which links only SUNDIALS and libm; every other
# src/LAYER/*.c but src/cli/main.c goes into build/libcvtbench.a. Each
# tests/unit/core/test_*.c links libcvtcore.a alone (so the core cannot come to
# depend on curses, readline or process code without the build failing), every
# other tests/unit/test_*.c links both; every tests/shell/*.sh is a shell test.
# Adding a module or a test needs no change here.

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
LDLIBS_CORE = -lsundials_arkode -lsundials_cvode -lm
# SUNDIALS_PREFIX=DIR: a SUNDIALS 6.4 of DIR/include and DIR/lib instead of
# Debian's, whose archives are built without optimization (README, Tests
# and speed: the default run 0.36 ms against 0.46-0.48 ms).
SUNDIALS_PREFIX ?=
ifneq ($(SUNDIALS_PREFIX),)
CPPFLAGS += -I$(SUNDIALS_PREFIX)/include
LDLIBS_CORE = -L$(SUNDIALS_PREFIX)/lib -lsundials_arkode -lsundials_cvode -lsundials_sunlinsoldense \
	-lsundials_sunmatrixdense -lsundials_nvecserial -lsundials_generic -lm
endif
LDLIBS_FRONT = -lcsv -lreadline $(shell pkg-config --libs ncursesw 2>/dev/null || echo -lncursesw -ltinfo) -lfftw3 -lgsl -lgslcblas
LDLIBS = $(LDLIBS_FRONT) $(LDLIBS_CORE)
# The program is linked statically, libc and libm too: a process that maps
# no shared library starts without the dynamic loader, and `cvtbench run
# --summary` costs ~0.7 ms of CPU more than /bin/true, ~2.8 ms with libc and
# libm shared (README, Tests and speed). readline's five user
# lookups go to src/process/passwd.c (--wrap: glibc's would need NSS's
# shared modules at run time, and the linker warns of each); -u pulls that
# file out of the archive before readline asks for it. Debian's archives
# are not position independent, hence -no-pie. Sanitizers need the dynamic
# loader, valgrind's memcheck a shared libc (it replaces malloc there):
# `make asan` and the tests' $(SHARED_BIN) link shared, as the Debian
# package does (STATIC_LIBS=no in debian/rules: Debian wants shared
# libraries, not embedded copies).
STATIC_LIBS ?= yes
PASSWD_WRAP = getpwnam getpwuid setpwent getpwent endpwent
ifeq ($(STATIC_LIBS),yes)
LDFLAGS_BIN = -static -no-pie $(PASSWD_WRAP:%=-Wl,--wrap=%) -Wl,-u,__wrap_getpwnam
SHARED_BIN = $(BUILD)/cvtbench-shared
else
LDFLAGS_BIN =
SHARED_BIN = $(BIN)
endif

VERSION := $(shell cat VERSION 2>/dev/null || echo 0.0.0)
CPPFLAGS += -DCVT_VERSION='"$(VERSION)"'

LAYERS := core lang analysis render process tui cli
CORE_SRC := $(wildcard src/core/*.c)
CORE_OBJ := $(CORE_SRC:src/%.c=$(BUILD)/obj/%.o)
FRONT_SRC := $(filter-out src/cli/main.c,$(wildcard $(patsubst %,src/%/*.c,$(filter-out core,$(LAYERS)))))
FRONT_OBJ := $(FRONT_SRC:src/%.c=$(BUILD)/obj/%.o)
LIB_SRC := $(CORE_SRC) $(FRONT_SRC)
LIB_OBJ := $(CORE_OBJ) $(FRONT_OBJ)
MAIN_OBJ := $(BUILD)/obj/cli/main.o
CORE_LIB := $(BUILD)/libcvtcore.a
FRONT_LIB := $(BUILD)/libcvtbench.a
UNIT_CORE_SRC := $(wildcard tests/unit/core/test_*.c)
UNIT_CORE_BIN := $(UNIT_CORE_SRC:tests/unit/core/%.c=$(BUILD)/tests/%)
UNIT_SRC := $(wildcard tests/unit/test_*.c)
UNIT_BIN := $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/%) $(UNIT_CORE_BIN)
BIN := $(BUILD)/cvtbench

.PHONY: all deps test-deps run test build-tests asan bench install uninstall clean

# Builds only; `make deps` installs what the build needs.
all: $(BIN)

# Install the Debian packages the build (deps) or the tests (test-deps:
# cmocka, tmux, gnuplot, mandoc) need, but only when something is missing; a
# machine that has them is never touched.
deps:
	@./tests/deps.sh build

test-deps:
	@./tests/deps.sh test

$(BUILD)/obj/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(SAN) -c -o $@ $<

$(CORE_LIB): $(CORE_OBJ)
	$(AR) rcs $@ $^

$(FRONT_LIB): $(FRONT_OBJ)
	$(AR) rcs $@ $^

$(BIN): $(MAIN_OBJ) $(FRONT_LIB) $(CORE_LIB) $(BUILD)/link.stamp
	$(CC) $(ALL_CFLAGS) $(SAN) $(LDFLAGS_BIN) -o $@ $(filter-out %.stamp,$^) $(LDFLAGS) $(LDLIBS)

$(BUILD)/cvtbench-shared: $(MAIN_OBJ) $(FRONT_LIB) $(CORE_LIB)
	$(CC) $(ALL_CFLAGS) $(SAN) -o $@ $^ $(LDFLAGS) $(LDLIBS)

# the program is linked again when STATIC_LIBS changes
$(BUILD)/link.stamp: FORCE
	@mkdir -p $(@D)
	@echo '$(STATIC_LIBS)' | cmp -s - $@ || echo '$(STATIC_LIBS)' > $@

$(BUILD)/tests/%: tests/unit/core/%.c $(CORE_LIB) | $(BUILD)/tests
	$(CC) $(CPPFLAGS) -Itests/unit $(ALL_CFLAGS) $(SAN) -o $@ $< $(CORE_LIB) $(LDFLAGS) -lcmocka $(LDLIBS_CORE)

$(BUILD)/tests/%: tests/unit/%.c $(FRONT_LIB) $(CORE_LIB) | $(BUILD)/tests
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(SAN) -o $@ $< $(FRONT_LIB) $(CORE_LIB) $(LDFLAGS) -lcmocka $(LDLIBS)

$(BUILD)/tests:
	mkdir -p $@

# run and test install what they need first, then build in a second make,
# which reads the freshly installed pkg-config files. SCENARIO=FILE opens
# another scenario (a path, or a name on the search path).
SCENARIO ?= scenarios/default.scn
run: deps
	@$(MAKE) --no-print-directory $(BIN)
	$(BIN) tui '$(SCENARIO)'

# `make test T=NAME` runs one test (a unit test binary or a shell test, by
# its name: test_summary, test_cli_run); JOBS=N runs N at a time (default:
# one more than the cores, tests/run.sh).
T ?=
test: deps test-deps
	@$(MAKE) --no-print-directory build-tests
	@BUILD=$(BUILD) T='$(T)' JOBS='$(JOBS)' ./tests/run.sh

# The program, its completion, every unit test binary, and the program
# linked shared for valgrind (tests/run.sh: $$CVTBENCH_SHARED).
build-tests: $(BIN) $(SHARED_BIN) $(UNIT_BIN)

# The whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer,
# in a build tree of its own, linked shared (the sanitizers' runtime needs
# the dynamic loader).
asan: deps test-deps
	$(MAKE) test BUILD=build-asan STATIC_LIBS=no OPT='-O1 -g -fno-omit-frame-pointer' \
		SAN='-fsanitize=address,undefined -fno-sanitize-recover=all'

# (build-tests: tests/bench-tests.sh times the test suite)
bench: build-tests $(BUILD)/bench_run $(BUILD)/bench_integrator
	@BUILD=$(BUILD) ./tests/bench.sh

$(BUILD)/bench_run: tests/bench/bench_run.c $(FRONT_LIB) $(CORE_LIB)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -o $@ $< $(FRONT_LIB) $(CORE_LIB) $(LDFLAGS) $(LDLIBS)

# The shaft-method prototype, run by hand (tests/bench/bench_cruise_methods.c).
$(BUILD)/bench_cruise_methods: tests/bench/bench_cruise_methods.c $(FRONT_LIB) $(CORE_LIB)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -o $@ $< $(FRONT_LIB) $(CORE_LIB) $(LDFLAGS) $(LDLIBS)

# The integrator alone, run by hand (tests/bench/bench_integrator.c).
$(BUILD)/bench_integrator: tests/bench/bench_integrator.c $(CORE_LIB)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -o $@ $< $(CORE_LIB) $(LDFLAGS) $(LDLIBS_CORE)

DATADIR = $(PREFIX)/share/cvtbench/scenarios
SCENARIOS = $(patsubst scenarios/%,%,$(shell find scenarios -name '*.scn' -type f | LC_ALL=C sort))
BASH_COMPDIR = $(PREFIX)/share/bash-completion/completions
COMPLETION = $(BUILD)/completion/cvtbench

# Installs the binary, the man pages, the shipped scenarios (on the search
# path as PREFIX/share/cvtbench/scenarios) and the bash completion.
# DEPS= skips the package check (the Debian build: debian/rules).
# The installed binary is a copy linked for PREFIX in a folder of its own,
# $(INST_DIR) (named by a checksum of PREFIX and STATIC_LIBS): the prefix's
# scenario folder is compiled into searchpath.o, and installing must not
# relink $(BIN) under a `make test` that is running it.
DEPS ?= deps
INST_KEY := $(shell printf '%s %s' '$(PREFIX)' '$(STATIC_LIBS)' | cksum | cut -d' ' -f1)
INST_DIR = $(BUILD)/install-$(INST_KEY)
INST_BIN = $(INST_DIR)/cvtbench
$(INST_DIR)/searchpath.o: src/lang/searchpath.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -DCVT_DATADIR='"$(DATADIR)"' $(ALL_CFLAGS) $(SAN) -c -o $@ $<
$(INST_BIN): $(MAIN_OBJ) $(INST_DIR)/searchpath.o $(FRONT_LIB) $(CORE_LIB)
	$(CC) $(ALL_CFLAGS) $(SAN) $(LDFLAGS_BIN) -o $@ $^ $(LDFLAGS) $(LDLIBS)
$(INST_DIR)/completion: $(INST_BIN) completion/gen-completion.sh completion/cvtbench.bash
	sh completion/gen-completion.sh $(INST_BIN) > $@.tmp && mv $@.tmp $@
install: $(DEPS)
	@$(MAKE) --no-print-directory KEEP_PREFIX=1 $(INST_BIN) $(INST_DIR)/completion
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1 $(DESTDIR)$(PREFIX)/share/man/man5
	install -m 755 $(INST_BIN) $(DESTDIR)$(PREFIX)/bin/cvtbench
	install -m 644 man/cvtbench.1 $(DESTDIR)$(PREFIX)/share/man/man1/
	install -m 644 man/cvtbench-scenario.5 $(DESTDIR)$(PREFIX)/share/man/man5/
	for f in $(SCENARIOS); do \
		install -D -m 644 scenarios/$$f $(DESTDIR)$(DATADIR)/$$f || exit 1; \
	done
	install -D -m 644 $(INST_DIR)/completion $(DESTDIR)$(BASH_COMPDIR)/cvtbench

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/cvtbench $(DESTDIR)$(PREFIX)/share/man/man1/cvtbench.1 \
		$(DESTDIR)$(PREFIX)/share/man/man5/cvtbench-scenario.5 $(DESTDIR)$(BASH_COMPDIR)/cvtbench
	rm -rf $(DESTDIR)$(DATADIR)
	-rmdir $(DESTDIR)$(PREFIX)/share/cvtbench 2>/dev/null

# Fuzzes the command language with libFuzzer (clang): `make fuzz`, a bounded
# run of FUZZ_RUNS inputs (or FUZZ_TIME seconds), seeded with tests/fuzz/corpus
# and scenarios/; new inputs go to build-fuzz/corpus, crashes to build-fuzz/.
FUZZ_CC ?= clang
FUZZ_RUNS ?= 20000
FUZZ_TIME ?= 120
FUZZ_SAN = -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
.PHONY: fuzz
fuzz: deps test-deps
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
SOAK_PARTS ?= day corners pairs fuzz scripts
.PHONY: soak
soak: deps test-deps
	@$(MAKE) --no-print-directory build-tests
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
FIG_SCOOTER = scenarios/vehicles/scooter-125.scn
.PHONY: figures
figures: $(BIN)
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
	for m in 8 10 13; do \
		$(BIN) run $(FIG_SCOOTER) --set m_roller=$$m --csv $(FIG_DATA)/rollers-$${m}g.csv --every 0.01 \
			> /dev/null || exit 1; \
	done
	$(FIG_PLOT) $(FIG_DATA)/rollers-8g.csv $(FIG_DATA)/rollers-10g.csv $(FIG_DATA)/rollers-13g.csv \
		--channel n_p_rpm --vs v_kmh --title 'Shift curve of the 125 cc scooter, three roller masses' -o $(FIG_DIR)/shift-curve-rollers.png
	$(BIN) sweep $(FIG_SCOOTER) --vary m_roller=7:15:0.5 --metric t_0_50,shift_rpm_mean > $(FIG_DATA)/rollers.csv
	$(FIG_PLOT) $(FIG_DATA)/rollers.csv --channel t_0_50 --vs m_roller \
		--title '0-50 km/h time against roller mass (125 cc scooter)' -o $(FIG_DIR)/t-0-50-vs-roller.png
	$(FIG_PLOT) $(FIG_DATA)/rollers.csv --channel shift_rpm_mean --vs m_roller \
		--title 'Mean shift rpm against roller mass (125 cc scooter)' -o $(FIG_DIR)/shift-rpm-vs-roller.png

# ---- install, shell completion, Debian package (issue 14) ----
# The install prefix's scenario folder is compiled into the search path
# (src/lang/searchpath.c); the stamp rebuilds it when PREFIX changes.
# KEEP_PREFIX=1 (make install's own make) leaves the build's prefix as it
# is: the installed copy gets PREFIX from $$(INST_DIR)/searchpath.o instead.
ifneq ($(KEEP_PREFIX),)
BUILD_PREFIX := $(shell cat $(BUILD)/prefix.stamp 2>/dev/null || echo '$(PREFIX)')
else
BUILD_PREFIX = $(PREFIX)
endif
$(BUILD)/obj/lang/searchpath.o: CPPFLAGS += -DCVT_DATADIR='"$(BUILD_PREFIX)/share/cvtbench/scenarios"'
$(BUILD)/obj/lang/searchpath.o: $(BUILD)/prefix.stamp
$(BUILD)/prefix.stamp: FORCE
	@mkdir -p $(@D)
	@echo '$(BUILD_PREFIX)' | cmp -s - $@ || echo '$(BUILD_PREFIX)' > $@
.PHONY: FORCE
FORCE:

# bash completion, generated from the built program's tables (see
# completion/gen-completion.sh); part of every build.
.PHONY: completion
all build-tests: $(COMPLETION)
completion: $(COMPLETION)
$(COMPLETION): $(BIN) completion/gen-completion.sh completion/cvtbench.bash
	@mkdir -p $(@D)
	sh completion/gen-completion.sh $(BIN) > $@.tmp && mv $@.tmp $@

# The Debian package (debian/): dpkg-buildpackage writes beside the source
# folder, so `make deb` builds from a copy in DEB_DIR and leaves the .deb
# there; then lintian (LINTIAN= skips it) must report no errors.
# `make deb-test` extracts the .deb into a temporary root and runs the
# extracted binary on an installed scenario (tests/deb-test.sh).
# DEB_SEED=DIR (make test's tests/shell/test_install_deb.sh, DIR its build):
# the copy starts with DIR's objects and archives and dpkg-buildpackage
# skips its clean (-nc), so debian/rules' own make compiles only what the
# package builds differently, searchpath.o for PREFIX=/usr (no prefix stamp
# is copied), and links the program shared with Debian's LDFLAGS (nor a
# link stamp); the other objects keep DIR's flags. 8 s of CPU against 20 s
# for the whole compile with Debian's flags, which `make deb` without it
# (CI's make deb-test) still does. DIR's objects must be built without a
# sanitizer: the package links without one.
DEB_SEED ?=
DEB_DIR ?= $(BUILD)/deb
DEB_ARCH := $(shell dpkg --print-architecture 2>/dev/null || echo amd64)
DEB = $(DEB_DIR)/cvtbench_$(VERSION)_$(DEB_ARCH).deb
LINTIAN ?= lintian
DEB_JOBS ?= auto
.PHONY: deb deb-test
deb:
	@v=$$(dpkg-parsechangelog -S Version); [ "$$v" = "$(VERSION)" ] || \
		{ echo "deb: debian/changelog is at $$v, VERSION at $(VERSION)" >&2; exit 1; }
	rm -rf $(DEB_DIR)/cvtbench-$(VERSION)
	mkdir -p $(DEB_DIR)/cvtbench-$(VERSION)
	tar -cf - --exclude='./build*' --exclude=./.git --exclude=./debian/cvtbench \
		--exclude=./debian/.debhelper . | tar -xf - -C $(DEB_DIR)/cvtbench-$(VERSION)
	if [ -n "$(DEB_SEED)" ]; then mkdir -p $(DEB_DIR)/cvtbench-$(VERSION)/build && \
		cp -pR $(DEB_SEED)/obj $(DEB_SEED)/libcvtcore.a $(DEB_SEED)/libcvtbench.a \
			$(DEB_DIR)/cvtbench-$(VERSION)/build/; fi
	cd $(DEB_DIR)/cvtbench-$(VERSION) && dpkg-buildpackage -us -uc -b -J$(DEB_JOBS) $(if $(DEB_SEED),-nc)
	if [ -n "$(LINTIAN)" ]; then \
		$(LINTIAN) --fail-on error $(DEB_DIR)/cvtbench_$(VERSION)_$(DEB_ARCH).changes; fi
	@echo "deb: $(DEB)"

deb-test: deb $(BIN)
	sh tests/deb-test.sh $(DEB) $(BIN)
