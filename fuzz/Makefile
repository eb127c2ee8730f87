# libFuzzer targets for the readers of untrusted text (README.md here):
# config (INI file), override (-s), csv (plot's CSV reader), number
# (ss_number_parse and the CSV number writer), survey (a well survey CSV), tables (a string
# table CSV and the WITSML tubular and trajectory readers), data (plot --data's reader of any CSV). Standalone: compiles the
# library and the CLI sources each target needs with clang, instrumented for
# libFuzzer + AddressSanitizer + UndefinedBehaviorSanitizer, into build/.
#   make            build every target
#   make run        build, then run each for FUZZ_SECONDS on a copy of its corpus
#   make clean
CC = clang
FUZZ_SECONDS ?= 60
TARGETS = config override csv number survey tables data
B = build

SAN = -fsanitize=address,undefined -fno-sanitize-recover=all
WARN = -Wall -Wextra -Wpedantic -Wshadow -Werror
CFLAGS = -std=c11 -g -O1 -fno-omit-frame-pointer $(WARN) $(SAN) -fsanitize=fuzzer-no-link
CPPFLAGS = -I../include -I../src -I../cli $(shell pkg-config --cflags inih libcjson libxml-2.0) \
           -DSTICKSLIP_VERSION='"fuzz"' -DSTICKSLIP_REVISION='"fuzz"'
LDFLAGS = $(SAN) -fsanitize=fuzzer
LDLIBS = $(shell pkg-config --libs inih libcjson) -lsundials_cvode -lsundials_nvecserial -lsundials_sunmatrixdense \
         -lsundials_sunlinsoldense -lsundials_sunmatrixband -lsundials_sunlinsolband $(shell pkg-config --libs lapack) \
         -ludunits2 -lexpat -lpthread -ldl -lm

LIB_OBJ = $(patsubst ../src/%.c,$(B)/obj/src/%.o,$(wildcard ../src/*/*.c))
cli = $(patsubst %,$(B)/obj/cli/%.o,$(1))
COMMON = $(B)/obj/fuzz/fuzz_common.o $(B)/libstickslip-fuzz.a

.PHONY: all run clean
all: $(TARGETS:%=$(B)/fuzz_%)

$(B)/fuzz_config: $(B)/obj/fuzz/fuzz_config.o $(call cli,options units_out) $(COMMON)
$(B)/fuzz_override: $(B)/obj/fuzz/fuzz_override.o $(call cli,options units_out) $(COMMON)
$(B)/fuzz_csv: $(B)/obj/fuzz/fuzz_csv.o $(call cli,plot_csv plot_data history output format options distributed lumped json_out units_out) $(COMMON)
$(B)/fuzz_number: $(B)/obj/fuzz/fuzz_number.o $(call cli,format) $(COMMON)
$(B)/fuzz_survey: $(B)/obj/fuzz/fuzz_survey.o $(COMMON)
$(B)/fuzz_tables: $(B)/obj/fuzz/fuzz_tables.o $(COMMON)
$(B)/fuzz_data: $(B)/obj/fuzz/fuzz_data.o $(call cli,data_plot_read plot_data history output format options distributed lumped json_out units_out) $(COMMON)

$(TARGETS:%=$(B)/fuzz_%):
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(B)/libstickslip-fuzz.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $^

$(B)/obj/src/%.o: ../src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c -o $@ $<
$(B)/obj/cli/%.o: ../cli/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c -o $@ $<
$(B)/obj/fuzz/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c -o $@ $<

run: all
	FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_BUILD=$(B) sh run.sh $(TARGETS)

clean:
	rm -rf $(B)

-include $(shell find $(B)/obj -name '*.d' 2>/dev/null)
