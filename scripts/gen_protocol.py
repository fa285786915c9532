#!/usr/bin/env python3
"""Generate the firmware header and the Python module of the RoboBK wire protocol.

The one source is ``protocol/robobk-protocol.yaml``.  This script writes

* ``firmware/robobk/src/protocol_gen.h``: C macros, one struct per message with fields, and
  ``static inline`` pack/unpack functions (the firmware never indexes a payload by hand), and
* ``robobk/hardware/protocol_gen.py``: enums, struct formats, field names, limits,

both committed.  ``--check`` writes nothing and exits 1 if either file differs from
what the source produces (the test suite runs the same comparison).

Usage::

    python scripts/gen_protocol.py          # regenerate
    python scripts/gen_protocol.py --check  # fail on drift
"""


import argparse
import hashlib
import json
import re
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from petri.errors import NetFileError  # noqa: E402
from petri.yamlio import load_yaml, type_name  # noqa: E402

SOURCE = ROOT / "protocol" / "robobk-protocol.yaml"
HEADER = ROOT / "firmware" / "robobk" / "src" / "protocol_gen.h"
MODULE = ROOT / "robobk" / "hardware" / "protocol_gen.py"

#: scalar field types: (struct code, size, C type)
TYPES = {"u8": ("B", 1, "uint8_t"), "i8": ("b", 1, "int8_t"), "u16": ("H", 2, "uint16_t"),
         "i16": ("h", 2, "int16_t"), "u32": ("I", 4, "uint32_t"), "i32": ("i", 4, "int32_t")}
_ARRAY = re.compile(r"^(u8|i8|u16|i16|u32|i32)\[([1-9])\]$")
ENUMS = ("errors", "states", "alarms", "config_states", "flags")
TOP = ("version", "firmware_version", "f_cpu", "baud", "watchdog_ms", "frame", "limits",
       "commands", "replies", "events", "config", "eeprom", "axes", "step_tick_hz",
       "segment_ticks", "move_queue") + ENUMS
FRAME_KEYS = ("layout", "encoding", "delimiter", "max_payload", "crc_poly", "crc_init",
              "interbyte_timeout_ms")
#: the decoded frame's layout both codecs (frame.cpp, frames.py) implement: the source must
#: name this one, so a layout change cannot reach one side only
FRAME_LAYOUT = ["len", "seq", "payload", "crc"]
LIMIT_KEYS = ("move_target_max", "limit_debounce_ms", "contactor_settle_ms", "input_debounce_ms",
              "loadcell_hz", "loadcell_timeout_ms", "loadcell_startup_ms")
#: bytes a frame adds around its payload: len + seq + crc16 (decoded); COBS code byte + 2 delimiters
DECODED_OVERHEAD = 4
WIRE_OVERHEAD = 3


@dataclass(frozen=True)
class Field:
    name: str
    type: str     # scalar type
    count: int    # 1, or the length of an array

    @property
    def size(self) -> int:
        return TYPES[self.type][1] * self.count

    def names(self) -> tuple[str, ...]:
        """Host-side names: an array ``pos`` of 4 is ``pos0..pos3``."""
        return (self.name,) if self.count == 1 else tuple(f"{self.name}{i}" for i in range(self.count))

    @property
    def fmt(self) -> str:
        return TYPES[self.type][0] * self.count


@dataclass(frozen=True)
class Message:
    name: str
    code: int
    fields: tuple[Field, ...]

    @property
    def size(self) -> int:
        return sum(f.size for f in self.fields)

    @property
    def fmt(self) -> str:
        return "<" + "".join(f.fmt for f in self.fields)

    def names(self) -> tuple[str, ...]:
        return tuple(n for f in self.fields for n in f.names())


@dataclass(frozen=True)
class CommandSpec:
    name: str
    code: int
    idempotent: bool
    args: Message
    reply: Message


@dataclass(frozen=True)
class ConfigParam:
    name: str
    code: int
    min: int
    max: int
    default: tuple[int, ...]


class Spec:
    """The validated protocol source as typed records; every mistake names its line."""

    def __init__(self, doc):
        self.doc = doc
        d = doc.data
        if not isinstance(d, dict):
            raise doc.error((), "a mapping of protocol sections", type_name(d))
        for key in TOP:
            if key not in d:
                raise doc.error((), f"a key {key!r}", "no such key")
        self.d = d
        for key in ("version", "firmware_version", "f_cpu", "baud", "watchdog_ms", "axes",
                    "step_tick_hz", "segment_ticks", "move_queue"):
            self._int((key,), 1, 2**32 - 1)
        self.frame = self._section("frame", FRAME_KEYS)
        self.limits = self._section("limits", LIMIT_KEYS)
        self.eeprom = self._section("eeprom", ("magic", "layout"))
        if self.frame["layout"] != FRAME_LAYOUT:
            raise doc.error(("frame", "layout"), repr(FRAME_LAYOUT), repr(self.frame["layout"]))
        if self.frame["encoding"] != "COBS":
            raise doc.error(("frame", "encoding"), "COBS", repr(self.frame["encoding"]))
        self._int(("frame", "max_payload"), 1, 250)   # COBS: one code byte below 254 bytes
        self.commands = tuple(self._commands())
        self.replies = tuple(self._messages("replies"))
        self.events = tuple(self._messages("events"))
        self.enums = {sec: self._enum(sec) for sec in ENUMS}
        self.config = tuple(self._config())
        mp = self.frame["max_payload"]
        for c in self.commands:
            for key, msg, extra in (("args", c.args, 1), ("reply", c.reply, 2)):
                if msg.size + extra > mp:
                    raise doc.error(("commands", c.name, key),
                                    f"a payload of at most {mp} bytes", f"{msg.size + extra} bytes")
        for sec, msgs in (("replies", self.replies), ("events", self.events)):
            for m in msgs:
                if m.size + 1 > mp:
                    raise doc.error((sec, m.name), f"a payload of at most {mp} bytes",
                                    f"{m.size + 1} bytes")

    # -- validation helpers -------------------------------------------------------------------
    def _int(self, path, lo, hi):
        v = self.d
        for k in path:
            v = v[k]
        if not isinstance(v, int) or isinstance(v, bool) or not lo <= v <= hi:
            raise self.doc.error(path, f"an integer in {lo}..{hi}", type_name(v))
        return v

    def _section(self, sec, keys):
        v = self.d[sec]
        if not isinstance(v, dict):
            raise self.doc.error((sec,), "a mapping", type_name(v))
        for k in keys:
            if k not in v:
                raise self.doc.error((sec,), f"a key {k!r}", "no such key")
        return v

    def _items(self, sec):
        items = self.d[sec]
        if not isinstance(items, dict) or not items:
            raise self.doc.error((sec,), "a non-empty mapping", type_name(items))
        seen = {}
        for name, v in items.items():
            code = v.get("code") if isinstance(v, dict) else v
            if not isinstance(code, int) or isinstance(code, bool) or not 0 <= code <= 255:
                raise self.doc.error((sec, name), "an integer code 0..255", type_name(code))
            if code in seen:
                raise self.doc.error((sec, name), "a unique code",
                                     f"code {code:#04x} also used by {seen[code]}")
            seen[code] = name
            yield name, code, v

    def _fields(self, path, fields):
        if not isinstance(fields, list):
            raise self.doc.error(path, "a list of [name, type]", type_name(fields))
        out = []
        for i, f in enumerate(fields):
            m = _ARRAY.match(f[1]) if isinstance(f, list) and len(f) == 2 and isinstance(f[1], str) else None
            if (not isinstance(f, list) or len(f) != 2 or not isinstance(f[0], str)
                    or not f[0].isidentifier() or (f[1] not in TYPES and m is None)):
                raise self.doc.error(path + (i,), f"[name, type] with type one of {sorted(TYPES)} "
                                     "or an array such as i32[4]", repr(f))
            out.append(Field(f[0], m.group(1), int(m.group(2))) if m else Field(f[0], f[1], 1))
        return tuple(out)

    def _commands(self):
        for name, code, v in self._items("commands"):
            if not isinstance(v.get("idempotent"), bool):
                raise self.doc.error(("commands", name, "idempotent"), "true or false",
                                     type_name(v.get("idempotent")))
            yield CommandSpec(name, code, v["idempotent"],
                              Message(name, code, self._fields(("commands", name, "args"), v.get("args"))),
                              Message(name, code, self._fields(("commands", name, "reply"), v.get("reply"))))

    def _messages(self, sec):
        for name, code, v in self._items(sec):
            yield Message(name, code, self._fields((sec, name, "fields"), v.get("fields")))

    def _enum(self, sec):
        return tuple((name, code) for name, code, _ in self._items(sec))

    def _config(self):
        axes = self.d["axes"]
        for name, code, v in self._items("config"):
            for k in ("min", "max"):
                if not isinstance(v.get(k), int):
                    raise self.doc.error(("config", name, k), "an integer", type_name(v.get(k)))
            dflt = v.get("default")
            if not (isinstance(dflt, list) and len(dflt) == axes):
                raise self.doc.error(("config", name, "default"), f"a list of {axes} integers",
                                     type_name(dflt))
            for i, x in enumerate(dflt):
                if not isinstance(x, int) or (x != 0 and not v["min"] <= x <= v["max"]):
                    raise self.doc.error(("config", name, "default", i),
                                         f"0 or a value in [{v['min']}, {v['max']}]", type_name(x))
            yield ConfigParam(name, code, v["min"], v["max"], tuple(dflt))

    # -- derived values -------------------------------------------------------------------------
    @property
    def max_frame(self) -> int:
        """Largest decoded frame: len + seq + payload + crc16."""
        return self.frame["max_payload"] + DECODED_OVERHEAD

    @property
    def max_wire(self) -> int:
        """Largest frame on the wire: COBS adds one byte (< 254), plus two delimiters."""
        return self.max_frame + WIRE_OVERHEAD

    @property
    def protocol_hash(self) -> int:
        """First 32 bits of the SHA-256 of the source's data (comments and layout excluded)."""
        canon = json.dumps(self.d, sort_keys=True, separators=(",", ":")).encode()
        return int.from_bytes(hashlib.sha256(canon).digest()[:4], "little")

    @property
    def config_count(self) -> int:
        return max(p.code for p in self.config) + 1


def load_spec(path=SOURCE) -> Spec:
    return Spec(load_yaml(path))


def _camel(name: str) -> str:
    return "".join(w.capitalize() for w in name.lower().split("_"))


def _c_codec(out, msg: Message, kind: str):
    """A struct for ``msg``'s fields and its pack (or unpack) function."""
    if not msg.fields:
        return
    st = f"Rbk{_camel(msg.name)}{kind.capitalize()}"
    out.append(f"typedef struct {{")
    for f in msg.fields:
        arr = f"[{f.count}]" if f.count > 1 else ""
        out.append(f"    {TYPES[f.type][2]} {f.name}{arr};")
    out.append(f"}} {st};")
    fn = f"{msg.name.lower()}_{kind}"
    body, off = [], 0
    for f in msg.fields:
        sz = TYPES[f.type][1]
        for i in range(f.count):
            ref = f"v->{f.name}" + (f"[{i}]" if f.count > 1 else "")
            if kind == "args":   # unpack
                parts = " | ".join(f"((uint32_t)b[{off + k}] << {8 * k})" if k else f"(uint32_t)b[{off}]"
                                   for k in range(sz))
                body.append(f"    {ref} = ({TYPES[f.type][2]})({parts});")
            else:
                body.extend(f"    b[{off + k}] = (uint8_t)((uint32_t){ref} >> {8 * k});" for k in range(sz))
            off += sz
    if kind == "args":
        out.append(f"static inline void rbk_unpack_{fn}(const uint8_t *b, {st} *v) {{")
        out.extend(body)
    else:
        out.append(f"/* writes {off} bytes; returns {off} */")
        out.append(f"static inline uint8_t rbk_pack_{fn}(uint8_t *b, const {st} *v) {{")
        out.extend(body)
        out.append(f"    return {off};")
    out.append("}")
    out.append("")


def render_header(s: Spec) -> str:
    d, fr, lim = s.d, s.frame, s.limits
    out = ["/* Generated by scripts/gen_protocol.py from protocol/robobk-protocol.yaml."
           " Do not edit. */",
           "#ifndef ROBOBK_PROTOCOL_GEN_H", "#define ROBOBK_PROTOCOL_GEN_H", "",
           "#include <stdint.h>", ""]
    define = lambda n, v: out.append(f"#define {n:<34} {v}")  # noqa: E731
    define("RBK_PROTOCOL_VERSION", d["version"])
    define("RBK_PROTOCOL_HASH", f"0x{s.protocol_hash:08X}UL")
    define("RBK_FIRMWARE_VERSION", f"0x{d['firmware_version']:04X}")
    define("RBK_F_CPU", f"{d['f_cpu']}UL")
    define("RBK_BAUD", f"{d['baud']}UL")
    define("RBK_WATCHDOG_MS", d["watchdog_ms"])
    define("RBK_AXES", d["axes"])
    define("RBK_STEP_TICK_HZ", f"{d['step_tick_hz']}UL")
    define("RBK_SEGMENT_TICKS", d["segment_ticks"])
    define("RBK_MOVE_QUEUE", d["move_queue"])
    define("RBK_DELIMITER", f"0x{fr['delimiter']:02X}")
    define("RBK_MAX_PAYLOAD", fr["max_payload"])
    define("RBK_FRAME_OVERHEAD", f"{DECODED_OVERHEAD}   /* decoded: len + seq + crc16 */")
    define("RBK_MAX_FRAME", f"{s.max_frame}   /* decoded: len + seq + payload + crc16 */")
    define("RBK_MAX_WIRE", f"{s.max_wire}   /* encoded: + COBS code byte + 2 delimiters */")
    define("RBK_CRC_POLY", f"0x{fr['crc_poly']:04X}")
    define("RBK_CRC_INIT", f"0x{fr['crc_init']:04X}")
    define("RBK_INTERBYTE_TIMEOUT_MS", fr["interbyte_timeout_ms"])
    define("RBK_MOVE_TARGET_MAX", f"0x{lim['move_target_max']:08X}L")
    for k in LIMIT_KEYS[1:]:
        define(f"RBK_{k.upper()}", lim[k])
    define("RBK_EEPROM_MAGIC", f"0x{s.eeprom['magic']:04X}")
    define("RBK_EEPROM_LAYOUT", s.eeprom["layout"])
    out.append("")
    idem = 0
    for c in s.commands:
        define(f"RBK_CMD_{c.name}", f"0x{c.code:02X}")
        define(f"RBK_CMD_{c.name}_ARGS_LEN", c.args.size)
        define(f"RBK_CMD_{c.name}_REPLY_LEN", c.reply.size)
        if c.idempotent:
            idem |= 1 << c.code
    define("RBK_IDEMPOTENT_MASK", f"0x{idem:08X}UL")
    out.append("")
    for m in s.replies:
        define(f"RBK_{m.name}", f"0x{m.code:02X}")
    for m in s.events:
        define(f"RBK_EVT_{m.name}", f"0x{m.code:02X}")
        define(f"RBK_EVT_{m.name}_LEN", m.size)
    out.append("")
    for sec, prefix in (("errors", "ERR"), ("states", "STATE"), ("alarms", "ALARM"),
                        ("config_states", "CONFIG"), ("flags", "FLAG")):
        for name, v in s.enums[sec]:
            define(f"RBK_{prefix}_{name}", f"0x{v:02X}" if sec == "flags" else v)
        out.append("")
    for p in s.config:
        define(f"RBK_CFG_{p.name}", p.code)
        define(f"RBK_CFG_{p.name}_MIN", f"{p.min}L")
        define(f"RBK_CFG_{p.name}_MAX", f"{p.max}L")
        define(f"RBK_CFG_{p.name}_DEFAULT", "{" + ", ".join(str(x) for x in p.default) + "}")
    define("RBK_CFG_COUNT", s.config_count)
    out += ["", "/* Field codecs: little-endian, as on the wire (after the type byte). */", ""]
    for c in s.commands:
        _c_codec(out, c.args, "args")
        _c_codec(out, c.reply, "reply")
    for m in s.events:
        _c_codec(out, m, "event")
    out += ["#endif", ""]
    return "\n".join(out)


def render_module(s: Spec) -> str:
    d, fr, lim = s.d, s.frame, s.limits
    o = ['"""The RoboBK wire protocol constants.',
         "",
         "Generated by ``scripts/gen_protocol.py`` from ``protocol/robobk-protocol.yaml``;"
         " do not edit.",
         '"""', "", "from enum import IntEnum, IntFlag", ""]
    for key, val in (("PROTOCOL_VERSION", d["version"]), ("PROTOCOL_HASH", s.protocol_hash),
                     ("FIRMWARE_VERSION", d["firmware_version"]), ("F_CPU", d["f_cpu"]),
                     ("BAUD", d["baud"]), ("WATCHDOG_MS", d["watchdog_ms"]), ("AXES", d["axes"]),
                     ("STEP_TICK_HZ", d["step_tick_hz"]), ("SEGMENT_TICKS", d["segment_ticks"]),
                     ("MOVE_QUEUE", d["move_queue"]), ("DELIMITER", fr["delimiter"]),
                     ("MAX_PAYLOAD", fr["max_payload"]), ("FRAME_OVERHEAD", DECODED_OVERHEAD),
                     ("MAX_FRAME", s.max_frame),
                     ("MAX_WIRE", s.max_wire), ("CRC_POLY", fr["crc_poly"]),
                     ("CRC_INIT", fr["crc_init"]),
                     ("INTERBYTE_TIMEOUT_MS", fr["interbyte_timeout_ms"]),
                     ("MOVE_TARGET_MAX", lim["move_target_max"]),
                     ("LIMIT_DEBOUNCE_MS", lim["limit_debounce_ms"]),
                     ("CONTACTOR_SETTLE_MS", lim["contactor_settle_ms"]),
                     *((k.upper(), lim[k]) for k in LIMIT_KEYS[3:]),
                     ("EEPROM_MAGIC", s.eeprom["magic"]), ("EEPROM_LAYOUT", s.eeprom["layout"])):
        o.append(f"{key} = {val!r}")
    o.append("")

    def enum(cls, base, items):
        o.extend(["", f"class {cls}({base}):"])
        for n, c in items:
            o.append(f"    {n} = {c:#04x}")
        o.append("")

    enum("Command", "IntEnum", [(c.name, c.code) for c in s.commands])
    enum("Reply", "IntEnum", [(m.name, m.code) for m in s.replies])
    enum("Event", "IntEnum", [(m.name, m.code) for m in s.events])
    enum("Error", "IntEnum", s.enums["errors"])
    enum("State", "IntEnum", s.enums["states"])
    enum("Alarm", "IntEnum", s.enums["alarms"])
    enum("ConfigState", "IntEnum", s.enums["config_states"])
    enum("Flag", "IntFlag", s.enums["flags"])
    enum("Config", "IntEnum", [(p.name, p.code) for p in s.config])

    def table(name, items):
        o.append(f"{name} = {{")
        for k, v in items:
            o.append(f"    {k}: {v!r},")
        o.append("}")

    o.append("")
    table("ARGS_FORMAT", [(f"Command.{c.name}", c.args.fmt) for c in s.commands])
    table("ARGS_FIELDS", [(f"Command.{c.name}", c.args.names()) for c in s.commands])
    table("REPLY_FORMAT", [(f"Command.{c.name}", c.reply.fmt) for c in s.commands])
    table("REPLY_FIELDS", [(f"Command.{c.name}", c.reply.names()) for c in s.commands])
    table("IDEMPOTENT", [(f"Command.{c.name}", c.idempotent) for c in s.commands])
    table("EVENT_FORMAT", [(f"Event.{m.name}", m.fmt) for m in s.events])
    table("EVENT_FIELDS", [(f"Event.{m.name}", m.names()) for m in s.events])
    table("CONFIG_RANGE", [(f"Config.{p.name}", (p.min, p.max)) for p in s.config])
    table("CONFIG_DEFAULT", [(f"Config.{p.name}", p.default) for p in s.config])
    o.append("")
    return "\n".join(o)


def outputs(spec: Spec | None = None) -> dict[Path, str]:
    """Map of generated file -> the text the source produces."""
    spec = spec or load_spec()
    return {HEADER: render_header(spec), MODULE: render_module(spec)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="fail if the generated files drifted")
    args = ap.parse_args(argv)
    try:
        outs = outputs()
    except NetFileError as exc:
        print(f"gen_protocol: error: {exc}", file=sys.stderr)
        return 2
    stale = []
    for path, text in outs.items():
        old = path.read_text(encoding="utf-8") if path.exists() else None
        if old != text:
            stale.append(path)
            if not args.check:
                path.write_text(text, encoding="utf-8")
    if args.check and stale:
        for p in stale:
            print(f"gen_protocol: {p.relative_to(ROOT)} is out of date; "
                  "run scripts/gen_protocol.py", file=sys.stderr)
        return 1
    for p in stale:
        print(f"wrote {p.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
