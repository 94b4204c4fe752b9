# CYJ Hand-0 firmware: avr-gcc + avr-libc, ATmega2560 at 16 MHz.
# Outputs in ../build/: cyj_hand0.elf, cyj_hand0.hex, cyj_hand0.map.
MCU = atmega2560
F_CPU = 16000000UL
BUILD ?= ../build
CC = avr-gcc
OBJCOPY = avr-objcopy
SIZE = avr-size
CFLAGS = -mmcu=$(MCU) -DF_CPU=$(F_CPU) -Os -std=gnu99 -Wall -Wextra -Werror \
         -ffunction-sections -fdata-sections -fshort-enums
LDFLAGS = -mmcu=$(MCU) -Wl,--gc-sections -Wl,-Map=$(BUILD)/cyj_hand0.map

SOURCES = main.c executor.c outputs.c protocol.c frame.c uart.c
HEADERS = $(wildcard *.h)
OBJECTS = $(SOURCES:%.c=$(BUILD)/obj/%.o)

all: $(BUILD)/cyj_hand0.hex

$(BUILD)/obj/%.o: %.c $(HEADERS) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/cyj_hand0.elf: $(OBJECTS)
	$(CC) $(LDFLAGS) $(OBJECTS) -o $@
	$(SIZE) --format=avr --mcu=$(MCU) $@ || $(SIZE) $@

$(BUILD)/cyj_hand0.hex: $(BUILD)/cyj_hand0.elf
	$(OBJCOPY) -O ihex -R .eeprom $< $@

clean:
	rm -rf $(BUILD)/obj $(BUILD)/cyj_hand0.*

.PHONY: all clean
