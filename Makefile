# dymoflaps - see README.md.  `make run` and `make check` do all set-up.
CC      ?= cc
PREFIX  ?= /usr/local
VERSION := 0.1.0
CFLAGS  ?= -O2 -g
# Always added, even when CFLAGS is given on the command line (sanitize).
DMF_CFLAGS := -std=c11 -fopenmp -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -Wmissing-prototypes -Werror \
           -Iinclude -DDMF_VERSION='"$(VERSION)"' -DDMF_DATADIR='"$(PREFIX)/share/dymoflaps"' \
           -DDMF_BUILD_DATADIR='"$(CURDIR)/data"'
LDLIBS  := -fopenmp -lsqlite3 -lgsl -ludunits2 -llapacke -llapack -lblas -lm
BUILD   ?= build
# Each object's header dependencies, written by the compiler next to it
# (-MMD: the headers it includes; -MP: a phony rule each, so that a removed
# header does not break the build).
DEPFLAGS = -MMD -MP -MF $(basename $@).d -MT $@

CORE_SRC := $(wildcard src/core/*.c src/aero/*.c src/model/*.c src/sim/*.c src/analysis/*.c \
              src/store/*.c src/plot/*.c src/run/*.c)
CLI_SRC  := $(wildcard src/cli/*.c)
SQL_SRC  := $(wildcard src/store/*.sql)
CORE_OBJ := $(CORE_SRC:%.c=$(BUILD)/%.o) $(SQL_SRC:src/store/%.sql=$(BUILD)/gen/%_sql.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o)
LIB      := $(BUILD)/libdmf.a
BIN      := $(BUILD)/dymoflaps
UNIT_SRC := $(wildcard tests/unit/test_*.c)
UNIT_BIN := $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/%)
SH_TESTS := $(wildcard tests/cli/*.sh tests/validation/*.sh tests/store/*.sh tests/plot/*.sh \
              tests/fuzz/*.sh) \
            scripts/check-layers.sh
# The slowest first, so that `make -j2 check` runs the others beside them.
SLOW_TESTS := tests/validation/thesis_tables.sh tests/validation/uvlm.sh $(BUILD)/tests/test_uvlm_unsteady \
              $(BUILD)/tests/test_uvlm_freewake tests/cli/test_interactive.sh
ALL_TESTS := $(SLOW_TESTS) $(filter-out $(SLOW_TESTS),$(UNIT_BIN) $(SH_TESTS)) man/dymoflaps.1
# T=...: the tests to run instead of all of them, named by path
# (tests/cli/test_run.sh, build/tests/test_quat, tests/unit/test_quat.c) or
# by unit-test name (test_quat); `man` is the man-page check.
test_id = $(if $(filter man,$1),man/dymoflaps.1,$(if $(filter tests/unit/%.c,$1),$(1:tests/unit/%.c=$(BUILD)/tests/%),$(if $(findstring /,$1),$1,$(BUILD)/tests/$1)))
TESTS    := $(if $(T),$(foreach t,$(T),$(call test_id,$t)),$(ALL_TESTS))
LOGDIR   := $(BUILD)/test-logs
BENCH_SRC := $(wildcard tests/bench/*.c)
BENCH_BIN := $(BENCH_SRC:tests/bench/%.c=$(BUILD)/bench/%)

.PHONY: all deps run check test sanitize san-bin fuzz bench install clean man man-check FORCE

all: $(BIN)

deps:
	@scripts/deps.sh

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DMF_CFLAGS) $(DEPFLAGS) -c $< -o $@

# The tree code's loops take square roots: without errno they vectorize.
$(BUILD)/src/aero/uvlm_tree.o: DMF_CFLAGS += -fno-math-errno

# The schema and its migrations ship as src/store/*.sql, embedded as C
# strings: src/store/NAME.sql becomes dmf_NAME_sql.
$(BUILD)/gen/%_sql.c: src/store/%.sql scripts/embed.sh
	@mkdir -p $(dir $@)
	scripts/embed.sh $< dmf_$*_sql > $@

# Keep the generated .c files (and so keep make quiet after the tests).
.PRECIOUS: $(BUILD)/gen/%_sql.c

$(BUILD)/gen/%_sql.o: $(BUILD)/gen/%_sql.c
	$(CC) $(CFLAGS) $(DMF_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(LIB): $(CORE_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BIN): $(CLI_OBJ) $(LIB)
	$(CC) $(CFLAGS) $(DMF_CFLAGS) $(LDFLAGS) $(CLI_OBJ) $(LIB) -lreadline $(LDLIBS) -o $@
	@[ "$(BUILD)" != build ] || ln -sf build/dymoflaps dymoflaps

$(BUILD)/tests/%: tests/unit/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DMF_CFLAGS) $(DEPFLAGS) $(LDFLAGS) -Itests/unit $< $(LIB) -lcmocka $(LDLIBS) -o $@

$(BUILD)/bench/%: tests/bench/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DMF_CFLAGS) $(DEPFLAGS) -O3 -march=native $< $(LIB) $(LDLIBS) -o $@

-include $(wildcard $(BUILD)/src/*/*.d $(BUILD)/gen/*.d $(BUILD)/tests/*.d $(BUILD)/bench/*.d)

run: deps $(BIN)
	./$(BIN)

# Every test (or those of T=...): unit (cmocka), command-line (the real
# binary on scripts), the layer check, man-page lint; ends with one line
# "N passed, N failed".  Each test is a target of its own, its output in
# $(LOGDIR)/TEST.log: `make -j2 check` runs two at a time.
check: deps
	@$(MAKE) --no-print-directory test

# The unit-test binaries named here too, or make deletes them afterwards as
# intermediate files of the log rule.
test: $(filter $(UNIT_BIN),$(TESTS)) $(TESTS:%=$(LOGDIR)/%.log)
	@BUILD=$(BUILD) tests/run_all.sh --summary $(LOGDIR) $(TESTS)

$(LOGDIR)/%.log: % $(BIN) FORCE
	@BUILD=$(BUILD) tests/run_all.sh --one $< $@

$(foreach t,$(TESTS),$(if $(filter $(ALL_TESTS),$t),,$(error T=$(T): no test $t; the tests are $(ALL_TESTS))))

# The sanitizer build (make sanitize, make fuzz, tests/fuzz/test_fuzz.sh).
SAN_CFLAGS  := -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
SAN_LDFLAGS := -fsanitize=address,undefined
sanitize: deps
	@$(MAKE) --no-print-directory BUILD=build-san \
	  CFLAGS="$(SAN_CFLAGS)" LDFLAGS="$(SAN_LDFLAGS)" test

# The sanitizer build of the program alone.
san-bin:
	@$(MAKE) --no-print-directory BUILD=build-san CFLAGS="$(SAN_CFLAGS)" LDFLAGS="$(SAN_LDFLAGS)" \
	  build-san/dymoflaps

# N generated command scripts (tests/fuzz/fuzz.py) against the sanitizer
# build, each under timeout; failing scripts are kept in
# build-san/fuzz-failures/.  FUZZ_SEED picks the scripts (default 1).
N ?= 1000
FUZZ_SEED ?= 1
fuzz: deps san-bin
	@python3 tests/fuzz/fuzz.py build-san/dymoflaps -n $(N) --seed $(FUZZ_SEED) \
	  --failures build-san/fuzz-failures

bench: deps $(BENCH_BIN) $(BIN)
	@for b in $(BENCH_BIN); do $$b || exit 1; done

install: $(BIN)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1 \
	  $(DESTDIR)$(PREFIX)/share/dymoflaps
	install -m 755 $(BIN) $(DESTDIR)$(PREFIX)/bin/dymoflaps
	install -m 644 man/dymoflaps.1 $(DESTDIR)$(PREFIX)/share/man/man1/dymoflaps.1
	install -m 644 data/*.dmf $(DESTDIR)$(PREFIX)/share/dymoflaps/

# Regenerate the man page's tables (commands, parameters, variables) from
# the program's own tables; `make check` fails when the page is stale.
man: $(BIN)
	scripts/genman.sh $(BIN) man/dymoflaps.1.in > man/dymoflaps.1

clean:
	rm -rf build build-san dymoflaps
