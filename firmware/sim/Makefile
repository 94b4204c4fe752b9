# The simavr harness: gcc against Debian's libsimavr-dev, libsimavrparts and libelf-dev.
BUILD ?= ../build
CC = gcc
CFLAGS = -O2 -Wall -Wextra -std=gnu11 -I/usr/include/simavr
LDLIBS = -lsimavr -lsimavrparts -lelf -lutil -lpthread

all: $(BUILD)/cyj_sim

$(BUILD)/cyj_sim: cyj_sim.c Makefile
	@mkdir -p $(BUILD)
	$(CC) $(CFLAGS) $< -o $@ $(LDLIBS)

clean:
	rm -f $(BUILD)/cyj_sim

.PHONY: all clean
