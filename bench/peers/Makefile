# The C peers of the peer benchmark (run.sh), kept out of the main CMake
# build so that `make test` never needs GSL or SUNDIALS. Links the static
# library of an existing build: make STICKSLIP_BUILD=../../build
STICKSLIP_BUILD ?= ../../build
OUT ?= build
CC ?= cc
CFLAGS ?= -O2
WARN = -std=c11 -Wall -Wextra -Wpedantic -Wshadow
GSL_CFLAGS := $(shell pkg-config --cflags gsl 2>/dev/null)
GSL_LIBS := $(shell pkg-config --libs gsl 2>/dev/null || echo -lgsl -lgslcblas)
# Debian's libsundials-dev ships no .pc files.
CVODE_LIBS = -lsundials_cvode -lsundials_nvecserial -lsundials_sunmatrixdense \
             -lsundials_sunlinsoldense -lsundials_sunnonlinsolfixedpoint

PEERS = $(OUT)/stickslip_peer $(OUT)/gsl_peer $(OUT)/cvode_peer

.PHONY: all clean
all: $(PEERS)

$(OUT):
	mkdir -p $(OUT)

$(OUT)/stickslip_peer: stickslip_peer.c peer_common.c peer_common.h $(STICKSLIP_BUILD)/libstickslip.a | $(OUT)
	$(CC) $(WARN) $(CFLAGS) -I../../include -o $@ stickslip_peer.c peer_common.c $(STICKSLIP_BUILD)/libstickslip.a -lm

$(OUT)/gsl_peer: gsl_peer.c peer_common.c peer_common.h | $(OUT)
	$(CC) $(WARN) $(CFLAGS) $(GSL_CFLAGS) -o $@ gsl_peer.c peer_common.c $(GSL_LIBS) -lm

$(OUT)/cvode_peer: cvode_peer.c peer_common.c peer_common.h | $(OUT)
	$(CC) $(WARN) $(CFLAGS) -o $@ cvode_peer.c peer_common.c $(CVODE_LIBS) -lm

clean:
	rm -rf $(OUT)
