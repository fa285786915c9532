"""Pairing by QR code: the terminal's and the caregiver screen's codes decode (OpenCV's QR
detector) to the LAN address with a one-time code, which a device trades for a cookie that
outlasts a restart; no secret stays in the address."""

from __future__ import annotations

import re

import cv2
import httpx
import numpy as np
from playwright.sync_api import expect

from .panel_helpers import serve

_TOP = {"█": 255, "▀": 255, "▄": 0, " ": 0}      # segno's compact blocks: light is drawn
_BOTTOM = {"█": 255, "▀": 0, "▄": 255, " ": 0}


def _decode(img) -> str:
    """OpenCV's QR decoders in turn (its classic one misses about 1 code in 400 that its
    ArUco-based one reads)."""
    img = cv2.copyMakeBorder(img, 40, 40, 40, 40, cv2.BORDER_CONSTANT, value=255)
    return (cv2.QRCodeDetector().detectAndDecode(img)[0]
            or cv2.QRCodeDetectorAruco().detectAndDecode(img)[0])


def _terminal_qr(lines) -> tuple[str, str]:
    """(printed code, decoded text) of the last QR code ``robobk serve`` printed."""
    at = max(i for i, l in enumerate(lines) if "pairing code" in l)
    code = re.search(r"pairing code (\d{6})", lines[at]).group(1)
    block = []
    for line in lines[at + 1:]:
        text = line.rstrip("\n")
        if not text or set(text) - set(_TOP):
            break
        block.append(text)
    rows = [r for text in block for r in ([_TOP[c] for c in text], [_BOTTOM[c] for c in text])]
    img = cv2.resize(np.array(rows, np.uint8), None, fx=8, fy=8, interpolation=cv2.INTER_NEAREST)
    return code, _decode(img)


def _pair_url(text, port):
    m = re.fullmatch(rf"http://(\d+\.\d+\.\d+\.\d+):{port}/login#code=(\d{{6}})", text)
    assert m, f"expected the LAN address and a code in the QR code, found {text!r}"
    return m.group(1), m.group(2)


def test_the_terminal_qr_code_pairs_once_and_the_cookie_outlasts_a_restart(tmp_path):
    s = serve(tmp_path, "--host", "0.0.0.0")
    try:
        port = s.url.rsplit(":", 1)[1]
        printed, text = _terminal_qr(s.lines)
        lan, code = _pair_url(text, port)
        assert code == printed and f"this machine is {lan} on its network" in "".join(s.lines)
        assert s.token not in text                      # the QR code never carries the token
        r = httpx.post(s.url + "/api/pair", json={"code": code})
        assert r.status_code == 200
        cookies = r.cookies
        assert httpx.get(s.url + "/api/state", cookies=cookies).status_code == 200
        assert httpx.post(s.url + "/api/pair", json={"code": code}).status_code == 401
        fresh, text2 = _terminal_qr(s.lines)            # a new code, in a new QR code
        assert fresh != code and _pair_url(text2, port)[1] == fresh
    finally:
        s.stop()
    again = serve(tmp_path, "--host", "0.0.0.0")        # the next run: the device stays paired
    try:
        assert httpx.get(again.url + "/api/state", cookies=cookies).status_code == 200
        assert httpx.get(again.url + "/api/state").status_code == 401
    finally:
        again.stop()


def test_the_caregiver_screen_shows_the_current_code_as_a_qr_code_a_phone_pairs_with(tmp_path,
                                                                                      browser):
    s = serve(tmp_path, "--host", "0.0.0.0")
    try:
        port = s.url.rsplit(":", 1)[1]
        carer = browser.new_context(viewport={"width": 1280, "height": 1000})
        page = carer.new_page()
        page.goto(s.url + f"/login#token={s.token}")
        expect(page.get_by_role("status")).to_have_text(re.compile("^X0"), timeout=60_000)
        page.locator("#pair summary").click()
        qr = page.get_by_role("img", name="QR code that pairs a phone with this panel")
        expect(qr).to_be_visible()
        page.wait_for_function("document.getElementById('pair-qr').naturalWidth > 0")
        shot = cv2.imdecode(np.frombuffer(qr.screenshot(), np.uint8), cv2.IMREAD_GRAYSCALE)
        text = _decode(shot)
        lan, code = _pair_url(text, port)
        assert code == _terminal_qr(s.lines)[0]          # the code the terminal shows now
        phone = browser.new_context(viewport={"width": 390, "height": 844})
        ph = phone.new_page()
        ph.goto(s.url + f"/login#code={code}")           # the QR's address, over loopback here
        expect(ph.get_by_role("status")).to_have_text(re.compile("^X0"), timeout=60_000)
        assert ph.url == s.url + "/" and code not in ph.evaluate("location.href")
        assert any(c["name"] == "robobk_panel" and c["expires"] > 0 for c in phone.cookies())
        carer.close(), phone.close()
    finally:
        s.stop()
