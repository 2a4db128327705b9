# shearwarp - a CPU volume renderer (shear-warp factorization, transparency ruler)
#
# make            build the library, the CLI and the example  (build/)
# make demo       install missing Debian packages, build, render demo.png
# make test       build and run the cmocka suites
# make help       list the targets

# ---- knobs -----------------------------------------------------------------
CC      ?= cc
AR      ?= ar
OPT     ?= -O2
CFLAGS  ?= $(OPT) -g
PREFIX  ?= /usr/local
DESTDIR ?=
BUILD   ?= build
V       ?= 0

WARN := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
        -Wvla -Wpointer-arith -Wformat=2 -Wundef -Wcast-align
STD  := -std=c11 -D_POSIX_C_SOURCE=200809L
ALL_CFLAGS := $(STD) $(WARN) $(CFLAGS) -Iinclude -MMD -MP -pthread
LIBS := -lpng -lz -lm -pthread
TEST_LIBS := -lcmocka

ifeq ($(V),0)
Q := @
else
Q :=
endif

# ---- what gets built -------------------------------------------------------
LIB_SRC   := $(wildcard src/*.c)
LIB_OBJ   := $(LIB_SRC:%.c=$(BUILD)/%.o)
LIB       := $(BUILD)/libshearwarp.a
TOOLS     := $(BUILD)/shearwarp $(BUILD)/example
TEST_SRC  := $(wildcard tests/test_*.c)
TEST_BIN  := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_SUPPORT_SRC := $(filter-out $(TEST_SRC),$(wildcard tests/*.c))
TEST_SUPPORT_OBJ := $(TEST_SUPPORT_SRC:%.c=$(BUILD)/%.o)

.PHONY: all demo test check deps help clean
.SECONDARY:
all: $(LIB) $(TOOLS)

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	@[ "$(V)" != 0 ] || echo "  CC      $<"
	$(Q)$(CC) $(ALL_CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@[ "$(V)" != 0 ] || echo "  AR      $@"
	$(Q)rm -f $@ && $(AR) rcs $@ $^

$(BUILD)/%: $(BUILD)/tools/%.o $(LIB)
	@[ "$(V)" != 0 ] || echo "  LD      $@"
	$(Q)$(CC) $(ALL_CFLAGS) $< $(LIB) $(LIBS) -o $@

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(TEST_SUPPORT_OBJ) $(LIB)
	@[ "$(V)" != 0 ] || echo "  LD      $@"
	$(Q)$(CC) $(ALL_CFLAGS) $< $(TEST_SUPPORT_OBJ) $(LIB) $(TEST_LIBS) $(LIBS) -o $@

# tests see the internal headers; tools see only include/
$(BUILD)/tests/%.o: ALL_CFLAGS += -Isrc

# ---- set-up, demo, tests ---------------------------------------------------
deps:
	$(Q)sh scripts/install-deps.sh

demo: deps
	$(Q)$(MAKE) --no-print-directory all
	./$(BUILD)/shearwarp --demo -o demo.png
	@echo "wrote demo.png"

test: deps
	$(Q)$(MAKE) --no-print-directory all $(TEST_BIN)
	$(Q)sh tests/run-tests.sh $(BUILD)

check: test

clean:
	rm -rf $(BUILD)

help:
	@echo "targets:"
	@echo "  all       build/libshearwarp.a, build/shearwarp, build/example (default)"
	@echo "  demo      install missing Debian packages, build, render demo.png"
	@echo "  test      build and run the unit suites (cmocka) and the CLI tests"
	@echo "  deps      install missing Debian packages (scripts/install-deps.sh)"
	@echo "  clean     remove build/"
	@echo "knobs: CC CFLAGS OPT PREFIX DESTDIR BUILD V=1"

-include $(LIB_OBJ:.o=.d) $(TEST_SUPPORT_OBJ:.o=.d) $(TEST_BIN:=.d) $(TOOLS:%=$(BUILD)/tools/%.d)
