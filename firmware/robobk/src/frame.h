/* frame.h - CRC-16/CCITT-FALSE, frame encoder and the byte-wise frame parser (portable).
 *
 * A frame is <len><seq><payload><crc16 hi><crc16 lo><sync>; len counts every byte of the
 * frame; the CRC covers len, seq and payload.  A SYNC byte between frames is idle filler.
 */
#ifndef ROBOBK_FRAME_H
#define ROBOBK_FRAME_H

#include <stdint.h>
#include "protocol_gen.h"

uint16_t crc16_ccitt(const uint8_t *data, uint8_t len);

/* Writes the frame into out (at least RBK_MAX_LEN bytes); returns its length, 0 if too long. */
uint8_t frame_encode(uint8_t *out, uint8_t seq, const uint8_t *payload, uint8_t n);

enum FrameResult { FRAME_NONE = 0, FRAME_OK, FRAME_BAD_CRC, FRAME_BAD };

struct FrameParser {
    uint8_t buf[RBK_MAX_LEN];
    uint8_t n;          /* bytes of the current frame received so far */
    uint8_t discard;    /* after a framing error: drop bytes until a SYNC */

    void reset() { n = 0; discard = 0; }
    /* Feed one byte; FRAME_OK when a whole valid frame is in buf. */
    FrameResult feed(uint8_t b);
    bool busy() const { return n != 0 || discard; }
    uint8_t seq() const { return buf[1]; }
    const uint8_t *payload() const { return buf + 2; }
    uint8_t payload_len() const { return buf[0] - 5; }
};

#endif
