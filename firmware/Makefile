# `make -C firmware` builds the CYJ Hand-0 firmware (build/cyj_hand0.elf and .hex);
# `make -C firmware sim` also builds the simavr harness (build/cyj_sim).
all:
	$(MAKE) -C cyj_hand0

sim: all
	$(MAKE) -C sim

clean:
	rm -rf build

.PHONY: all sim clean
