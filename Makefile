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
	$(BIN)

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

clean:
	rm -rf build build-asan

-include $(LIB_OBJ:.o=.d) $(MAIN_OBJ:.o=.d) $(UNIT_BIN:=.d)
