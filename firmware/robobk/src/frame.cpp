/* frame.cpp - see frame.h. */
#include "frame.h"

uint16_t crc16_ccitt(const uint8_t *data, uint8_t len) {
    uint16_t crc = RBK_CRC_INIT;
    while (len--) {
        crc ^= (uint16_t)(*data++) << 8;
        for (uint8_t i = 0; i < 8; i++)
            crc = (crc & 0x8000) ? (uint16_t)((crc << 1) ^ RBK_CRC_POLY) : (uint16_t)(crc << 1);
    }
    return crc;
}

uint8_t frame_encode(uint8_t *out, uint8_t seq, const uint8_t *payload, uint8_t n) {
    uint8_t len = (uint8_t)(n + 5);
    if (n + 5 > RBK_MAX_LEN) return 0;
    out[0] = len;
    out[1] = seq;
    for (uint8_t i = 0; i < n; i++) out[2 + i] = payload[i];
    uint16_t crc = crc16_ccitt(out, (uint8_t)(n + 2));
    out[n + 2] = (uint8_t)(crc >> 8);
    out[n + 3] = (uint8_t)crc;
    out[n + 4] = RBK_SYNC;
    return len;
}

FrameResult FrameParser::feed(uint8_t b) {
    if (discard) {
        if (b == RBK_SYNC) discard = 0;
        return FRAME_NONE;
    }
    if (n == 0) {
        if (b == RBK_SYNC) return FRAME_NONE;
        if (b < RBK_MIN_LEN || b > RBK_MAX_LEN) {
            discard = 1;
            return FRAME_BAD;
        }
    }
    buf[n++] = b;
    if (n < buf[0]) return FRAME_NONE;
    uint8_t len = n;
    n = 0;
    if (buf[len - 1] != RBK_SYNC) {
        discard = 1;
        return FRAME_BAD;
    }
    uint16_t crc = crc16_ccitt(buf, (uint8_t)(len - 3));
    if (crc != (uint16_t)((buf[len - 3] << 8) | buf[len - 2])) return FRAME_BAD_CRC;
    return FRAME_OK;
}
