// RoboBK firmware for Arduino Uno + CNC Shield V3 (see ../README.md).
// Opens in the Arduino IDE as a sketch; `make -C firmware` builds the same sources with
// plain avr-gcc.  Everything lives in src/: this file only starts it and loops.
#include "src/firmware.h"

void setup() { fw_setup(); }

void loop() { fw_loop(); }
