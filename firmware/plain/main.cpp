/* main.cpp - entry point for the plain avr-gcc build (the Arduino IDE supplies its own). */
void setup();
void loop();

int main() {
    setup();
    for (;;) loop();
}
