// Frame encoder/parser and CRC: round trips, resynchronisation, every corrupted byte rejected.
#include <doctest/doctest.h>
#include <cstring>
#include <random>
#include <vector>
#include "frame.h"

static std::vector<uint8_t> enc(uint8_t seq, const std::vector<uint8_t> &p) {
    std::vector<uint8_t> out(RBK_MAX_LEN);
    uint8_t n = frame_encode(out.data(), seq, p.data(), (uint8_t)p.size());
    out.resize(n);
    return out;
}

static int count_ok(FrameParser &fp, const std::vector<uint8_t> &bytes) {
    int ok = 0;
    for (uint8_t b : bytes) ok += fp.feed(b) == FRAME_OK;
    return ok;
}

TEST_CASE("CRC-16/CCITT-FALSE check value") {
    const uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    CHECK(crc16_ccitt(s, 9) == 0x29B1);
    CHECK(crc16_ccitt(s, 0) == 0xFFFF);
}

TEST_CASE("encode then parse returns the payload for every length") {
    std::mt19937 rng(1);
    for (int n = 1; n <= RBK_MAX_LEN - 5; n++) {
        std::vector<uint8_t> p(n);
        for (auto &b : p) b = (uint8_t)rng();
        auto f = enc((uint8_t)n, p);
        REQUIRE(f.size() == (size_t)n + 5);
        FrameParser fp;
        fp.reset();
        FrameResult r = FRAME_NONE;
        for (uint8_t b : f) r = fp.feed(b);
        REQUIRE(r == FRAME_OK);
        CHECK(fp.seq() == n);
        CHECK(fp.payload_len() == n);
        CHECK(std::memcmp(fp.payload(), p.data(), n) == 0);
    }
}

TEST_CASE("a too long payload is refused by the encoder") {
    std::vector<uint8_t> p(RBK_MAX_LEN - 4);
    uint8_t out[RBK_MAX_LEN];
    CHECK(frame_encode(out, 0, p.data(), (uint8_t)p.size()) == 0);
}

TEST_CASE("every single-byte corruption is rejected") {
    std::vector<uint8_t> p = {RBK_CMD_MOVE, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
    auto f = enc(42, p);
    for (size_t i = 0; i < f.size(); i++) {
        for (int bit = 0; bit < 8; bit++) {
            auto g = f;
            g[i] ^= (uint8_t)(1 << bit);
            FrameParser fp;
            fp.reset();
            CHECK_MESSAGE(count_ok(fp, g) == 0, "byte ", i, " bit ", bit);
        }
    }
}

TEST_CASE("the parser resynchronises after garbage and truncated frames") {
    // A random length byte can swallow up to RBK_MAX_LEN following bytes (the host then
    // retransmits); after that the SYNC the host sends before every frame resynchronises.
    auto good = enc(7, {RBK_CMD_PING});
    std::mt19937 rng(2);
    const int repeats = 12;   // 12 x 7 bytes > RBK_MAX_LEN + one frame
    for (int trial = 0; trial < 500; trial++) {
        std::vector<uint8_t> s;
        int junk = (int)(rng() % 40);
        for (int i = 0; i < junk; i++) s.push_back((uint8_t)rng());
        auto cut = enc(9, {RBK_CMD_STATUS});
        cut.resize(rng() % cut.size());
        s.insert(s.end(), cut.begin(), cut.end());
        for (int k = 0; k < repeats; k++) {
            s.push_back(RBK_SYNC);
            s.insert(s.end(), good.begin(), good.end());
        }
        FrameParser fp;
        fp.reset();
        int ok = count_ok(fp, s);
        CHECK(ok >= repeats - (RBK_MAX_LEN + 13) / 7);
        CHECK(ok <= repeats + 1);
    }
}

TEST_CASE("random streams essentially never yield a frame") {
    std::mt19937 rng(3);
    FrameParser fp;
    fp.reset();
    int ok = 0;
    for (int i = 0; i < 200000; i++) ok += fp.feed((uint8_t)rng()) == FRAME_OK;
    CHECK(ok <= 1);
}
