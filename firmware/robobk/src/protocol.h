/* protocol.h - frames on the serial line: parsing, ack/nak, duplicate suppression, events. */
#ifndef ROBOBK_PROTOCOL_H
#define ROBOBK_PROTOCOL_H

#include <stdint.h>

void protocol_init(void);
/* Read waiting bytes, dispatch complete frames (one per call), answer them. */
void protocol_poll(void);
void protocol_event(uint8_t code, const uint8_t *data, uint8_t n);

#endif
