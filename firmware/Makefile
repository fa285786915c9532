# RoboBK firmware: `make` (AVR image + size report), `make host-test` (portable core under
# ASan/UBSan with doctest), `make sim` (the simavr firmware-in-the-loop harness), `make fuzz`
# (libFuzzer targets for the host).
# Everything built goes to build/.
BUILD   ?= build
SRC     := robobk/src
MCU     := atmega328p
# F_CPU comes from the protocol source (the generated header), like every shared constant
F_CPU   := $(shell sed -n "s/^#define RBK_F_CPU *\\([0-9]*UL\\).*/\\1/p" $(SRC)/protocol_gen.h)

AVR_CXX  := avr-g++
AVR_OBJCOPY := avr-objcopy
AVR_SIZE := avr-size
AVR_FLAGS := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -Os -g -Wall -Wextra -std=gnu++11 \
    -ffunction-sections -fdata-sections -fno-exceptions -fno-threadsafe-statics -MMD -MP
AVR_LDFLAGS := -mmcu=$(MCU) -Wl,--gc-sections

AVR_SRCS := $(wildcard $(SRC)/*.cpp)
AVR_OBJS := $(patsubst $(SRC)/%.cpp,$(BUILD)/avr/%.o,$(AVR_SRCS)) \
    $(BUILD)/avr/robobk_ino.o $(BUILD)/avr/main.o

HOST_CXX ?= g++
HOST_FLAGS := -std=c++17 -g -O1 -Wall -Wextra -fsanitize=address,undefined \
    -fno-sanitize-recover=all -I$(SRC) -MMD -MP
CORE := frame ramp planner config outbox
HOST_OBJS := $(patsubst %,$(BUILD)/host/%.o,$(CORE)) \
    $(patsubst test/%.cpp,$(BUILD)/host/test_%.o,$(wildcard test/*.cpp))

SIM_CC ?= gcc
SIM_FLAGS := -std=gnu11 -O2 -g -Wall $(shell pkg-config --cflags simavr 2>/dev/null) -MMD -MP
SIM_LIBS := $(shell pkg-config --libs simavr 2>/dev/null || echo -lsimavr) -lelf -lutil -lm

.PHONY: all host-test sim size clean arduino fuzz flash
# the Uno's USB serial port and its bootloader (Optiboot: 115200 baud; an old Uno or a Nano
# clone with the old bootloader: AVRDUDE_BAUD=57600)
PORT ?=
AVRDUDE ?= avrdude
AVRDUDE_BAUD ?= 115200
all: $(BUILD)/robobk.hex size

$(BUILD)/avr/%.o: $(SRC)/%.cpp | $(BUILD)/avr
	$(AVR_CXX) $(AVR_FLAGS) -c $< -o $@
$(BUILD)/avr/robobk_ino.o: robobk/robobk.ino | $(BUILD)/avr
	$(AVR_CXX) $(AVR_FLAGS) -x c++ -c $< -o $@
$(BUILD)/avr/main.o: plain/main.cpp | $(BUILD)/avr
	$(AVR_CXX) $(AVR_FLAGS) -c $< -o $@
$(BUILD)/robobk.elf: $(AVR_OBJS)
	$(AVR_CXX) $(AVR_LDFLAGS) $^ -o $@ -lm
$(BUILD)/robobk.hex: $(BUILD)/robobk.elf
	$(AVR_OBJCOPY) -O ihex -R .eeprom $< $@
# `make -C firmware flash PORT=/dev/ttyACM0`: build and write the image with the Arduino
# bootloader (the EEPROM, where robobk doctor stores the home positions, is kept)
flash: $(BUILD)/robobk.hex
	@test -n "$(PORT)" || { echo "flash: expected PORT=/dev/ttyACM0 (the Uno's port), found none" >&2; exit 2; }
	@command -v $(AVRDUDE) >/dev/null || { echo "flash: expected avrdude on PATH (apt-get install avrdude; scripts/system-packages.txt), found none" >&2; exit 2; }
	$(AVRDUDE) -p m328p -c arduino -P $(PORT) -b $(AVRDUDE_BAUD) -D -U flash:w:$<:i
size: $(BUILD)/robobk.elf
	@$(AVR_SIZE) -C --mcu=$(MCU) $< 2>/dev/null || $(AVR_SIZE) $<

$(BUILD)/host/%.o: $(SRC)/%.cpp | $(BUILD)/host
	$(HOST_CXX) $(HOST_FLAGS) -c $< -o $@
$(BUILD)/host/test_%.o: test/%.cpp | $(BUILD)/host
	$(HOST_CXX) $(HOST_FLAGS) -c $< -o $@
$(BUILD)/host/core-tests: $(HOST_OBJS)
	$(HOST_CXX) $(HOST_FLAGS) $^ -o $@
host-test: $(BUILD)/host/core-tests
	$(BUILD)/host/core-tests

sim: $(BUILD)/robobk.elf $(BUILD)/robobk-sim
$(BUILD)/robobk-sim: sim/harness.c sim/hx711.c | $(BUILD)
	$(SIM_CC) $(SIM_FLAGS) $(filter %.c,$^) -o $@ $(SIM_LIBS)

# `make arduino`: the sketch built the way the Arduino IDE builds it (Debian's
# arduino-core-avr: the core as an archive, the core's main(), Arduino.h before the .ino).
ARDUINO_CORE ?= /usr/share/arduino/hardware/arduino/avr
CORE_DIR := $(ARDUINO_CORE)/cores/arduino
ARD_FLAGS := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -DARDUINO=10819 -DARDUINO_AVR_UNO -DARDUINO_ARCH_AVR \
    -DDECIMAL_DIG=__DECIMAL_DIG__ -Os -ffunction-sections -fdata-sections -MMD -MP \
    -I$(CORE_DIR) -I$(ARDUINO_CORE)/variants/standard
CORE_SRCS := $(wildcard $(CORE_DIR)/*.c $(CORE_DIR)/*.cpp $(CORE_DIR)/*.S)
CORE_OBJS := $(patsubst $(CORE_DIR)/%,$(BUILD)/arduino/core/%.o,$(CORE_SRCS))
SKETCH_OBJS := $(patsubst $(SRC)/%.cpp,$(BUILD)/arduino/%.o,$(AVR_SRCS)) $(BUILD)/arduino/robobk.ino.o

arduino: $(BUILD)/arduino/robobk.elf
	@$(AVR_SIZE) -C --mcu=$(MCU) $< 2>/dev/null || $(AVR_SIZE) $<
$(BUILD)/arduino/core/%.c.o: $(CORE_DIR)/%.c | $(BUILD)/arduino/core
	avr-gcc $(ARD_FLAGS) -std=gnu11 -c $< -o $@
$(BUILD)/arduino/core/%.cpp.o: $(CORE_DIR)/%.cpp | $(BUILD)/arduino/core
	$(AVR_CXX) $(ARD_FLAGS) -std=gnu++11 -fno-exceptions -fno-threadsafe-statics -c $< -o $@
$(BUILD)/arduino/core/%.S.o: $(CORE_DIR)/%.S | $(BUILD)/arduino/core
	avr-gcc $(ARD_FLAGS) -x assembler-with-cpp -c $< -o $@
$(BUILD)/arduino/core.a: $(CORE_OBJS)
	avr-ar rcs $@ $^
$(BUILD)/arduino/%.o: $(SRC)/%.cpp Makefile | $(BUILD)/arduino/core
	$(AVR_CXX) $(ARD_FLAGS) -std=gnu++11 -fno-exceptions -fno-threadsafe-statics -c $< -o $@
$(BUILD)/arduino/robobk.ino.cpp: robobk/robobk.ino | $(BUILD)/arduino/core
	{ echo '#include <Arduino.h>'; echo '#line 1 "robobk.ino"'; cat $<; } > $@
$(BUILD)/arduino/robobk.ino.o: $(BUILD)/arduino/robobk.ino.cpp
	$(AVR_CXX) $(ARD_FLAGS) -std=gnu++11 -fno-exceptions -I$(CURDIR)/robobk -c $< -o $@
$(BUILD)/arduino/robobk.elf: $(SKETCH_OBJS) $(BUILD)/arduino/core.a
	$(AVR_CXX) $(AVR_LDFLAGS) $(SKETCH_OBJS) $(BUILD)/arduino/core.a -o $@ -lm

# `make fuzz`: libFuzzer targets built for the host with Debian's clang and ASan/UBSan: the
# frame parser alone, and the protocol layer with the command table, planner, homing,
# configuration and safety over a fake step ISR and UART (fuzz/fake_hw.cpp).
FUZZ_CXX ?= clang++
COMMA := ,
FUZZ_FLAGS := -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
    -Ifuzz/include -I$(SRC) -Ifuzz
FUZZ_CORE := $(filter-out $(SRC)/stepper.cpp $(SRC)/serial.cpp $(SRC)/firmware.cpp $(SRC)/loadcell.cpp,$(AVR_SRCS))
fuzz: $(BUILD)/fuzz/fuzz-frame $(BUILD)/fuzz/fuzz-protocol $(BUILD)/fuzz/corrupt-frames
$(BUILD)/fuzz/fuzz-frame: fuzz/fuzz_frame.cpp $(SRC)/frame.cpp | $(BUILD)/fuzz
	$(FUZZ_CXX) $(FUZZ_FLAGS) $^ -o $@
$(BUILD)/fuzz/fuzz-protocol: fuzz/fuzz_protocol.cpp fuzz/fake_hw.cpp $(FUZZ_CORE) | $(BUILD)/fuzz
	$(FUZZ_CXX) $(FUZZ_FLAGS) $^ -o $@
# corrupted frames through the same code, one case a line (tests/fuzz/test_corrupt_frames.py)
$(BUILD)/fuzz/corrupt-frames: fuzz/corrupt_frames.cpp fuzz/fake_hw.cpp $(FUZZ_CORE) | $(BUILD)/fuzz
	$(FUZZ_CXX) $(subst fuzzer$(COMMA),,$(FUZZ_FLAGS)) $^ -o $@

$(BUILD) $(BUILD)/avr $(BUILD)/host $(BUILD)/arduino/core $(BUILD)/fuzz:
	mkdir -p $@

clean:
	rm -rf $(BUILD)

# header dependencies of every build (a changed header rebuilds what includes it)
-include $(wildcard $(BUILD)/avr/*.d $(BUILD)/host/*.d $(BUILD)/*.d $(BUILD)/arduino/*.d \
    $(BUILD)/fuzz/*.d)
