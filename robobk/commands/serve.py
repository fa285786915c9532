"""``robobk serve``: a meal with a web panel — the person's and the caregiver's controls.

Starts the feeding net's supervisor on the simulated arm (``--sim``, the default) or on
the firmware (``--port PORT``, ``--port sim`` for simavr) and serves the page and its JSON
API (see docs/panel.md).  It runs until stopped: Ctrl-C ends the meal safely (the stop
signal through the net: motion halts, drives off) and writes the log's end record.

Bound to 127.0.0.1 (the default) it serves this machine only; bound to any other address
(``--host 0.0.0.0``) every client needs the pairing token printed here.

Exit status: 0 after Ctrl-C, 2 bad input (a bad file, a busy port, a bad option).
"""

from __future__ import annotations

import math
import socket
import sys
import time
from pathlib import Path

from ..argtypes import integer
from ..profiles.cli import add_profile_options, load_profile

#: the same bound as ``robobk simulate --bites`` and ``robobk run --bites``
MAX_BITES = 1000


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "serve", help="run a meal with a web panel (start, pause, resume, next bite, stop)",
        description=__doc__.split("\n\n")[1])
    where = p.add_mutually_exclusive_group()
    where.add_argument("--sim", action="store_true", help="the simulated arm (default)")
    where.add_argument("--port", metavar="PORT", default=None,
                       help="the firmware on a serial port or pyserial URL, or 'sim' for simavr")
    p.add_argument("--camera", metavar="SRC", default=None,
                   help="show this camera on the page, with vision's detections (an index, "
                        "/dev/video0, a URL, a video or a folder of images)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to bind (default 127.0.0.1; any other needs the pairing token)")
    p.add_argument("--http-port", type=int, default=8000, metavar="N",
                   help="HTTP port (default 8000; 0 picks a free one)")
    p.add_argument("--scenario", metavar="FILE", default=None,
                   help="scenario file (default models/scenario.yaml)")
    p.add_argument("--person", metavar="SCRIPT", default=None,
                   help="the simulated person's script (a file or a name such as pause)")
    p.add_argument("--bites", type=integer(), default=None,
                   help="bites in the meal (default the profile's, else 3; at most the panel's "
                        "settings.max_bites)")
    p.add_argument("--plant", choices=("drake", "ideal"), default="drake",
                   help="with --sim: the Drake arm (default) or the ideal plant (perfect "
                        "steppers, no world: fast runs)")
    p.add_argument("--time-scale", type=float, default=1.0, metavar="F",
                   help="with --sim: simulated seconds per wall second (default 1)")
    p.add_argument("--mouth-open", action="store_true",
                   help="start each approach when the person opens their mouth; the bite "
                        "counts when it closes (models/panel.yaml mouth_open)")
    p.add_argument("--panel", metavar="FILE", default=None,
                   help="the panel's controls and timings (default models/panel.yaml)")
    p.add_argument("--voice", metavar="SRC", default=None,
                   help="voice commands (stop, pause, resume, next bite) heard in this 16 kHz "
                        "mono WAV, or '-' for a WAV stream on standard input (a microphone: "
                        "arecord -q -f S16_LE -r 16000 -c 1 -t wav | robobk serve --voice -)")
    p.add_argument("--voice-file", metavar="FILE", default=None,
                   help="the voice commands' phrases and thresholds (default models/voice.yaml)")
    p.add_argument("--no-camera", action="store_true", help="do not render the camera")
    p.add_argument("--hardware", metavar="FILE", default=None,
                   help="with --port: the hardware file robobk doctor wrote (required on a real "
                        "port: the home positions it measured; firmware/hardware.example.yaml)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write log.jsonl here (default runs/serve-<time>)")
    add_profile_options(p)
    p.set_defaults(func=run)


def _bind(host: str, port: int) -> socket.socket:
    from ..errors import RobobkError

    if not 0 <= port <= 65535:
        raise RobobkError(f"--http-port: expected 0 to 65535, found {port}")
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
    except socket.gaierror:
        raise RobobkError(f"--host: expected an address of this machine, found {host!r} "
                          f"(it does not resolve)") from None
    family, _, _, _, addr = infos[0]
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(addr)
    except OSError as exc:
        sock.close()
        raise RobobkError(f"--host {host} --http-port {port}: expected a free address to bind, "
                          f"found {exc.strerror.lower() if exc.strerror else exc}") from None
    sock.listen(64)
    return sock


def _voice(args, panel):
    """(spotter, audio chunks, voice config) for ``--voice``, or None; bad input raises."""
    if args.voice is None:
        if args.voice_file is not None:
            from ..errors import RobobkError
            raise RobobkError("--voice-file: expected --voice SRC with it, found none")
        return None
    from ..voice.config import load_voice_config
    from ..voice.spotter import Spotter, open_wav, wav_chunks

    cfg = load_voice_config(args.voice_file, panel=panel)
    spotter = Spotter(cfg)
    load_voice_config(args.voice_file, panel=panel, dictionary=spotter.knows)
    return spotter, wav_chunks(open_wav(args.voice), cfg.chunk_s, pace=True), cfg


def run(args) -> int:
    import uvicorn

    from ..errors import RobobkError
    from ..panel.app import create_app
    from ..panel.assembly import assemble
    from ..panel.security import Guard, new_token
    from ..panel.session import PanelSession

    profile, store = load_profile(args)         # checked as it is read: before anything else
    if store is not None:
        store.close()
    if args.bites is None:
        args.bites = profile.bites if profile is not None and profile.bites is not None else 3
    if profile is not None and profile.mouth_open and not args.mouth_open:
        args.mouth_open = True
    if not 1 <= args.bites <= MAX_BITES:
        raise RobobkError(f"--bites: expected an integer within 1..{MAX_BITES}, found {args.bites}")
    if not (math.isfinite(args.time_scale) and 0 < args.time_scale <= 1000):
        raise RobobkError(f"--time-scale: expected a number in (0, 1000], found {args.time_scale}")
    from petri.io import load_net

    from ..config.paths import NET_FILE
    from ..panel.config import load_panel_config

    from ..supervisor import JsonlLog

    # the evidence first: an existing log is never deleted or overwritten
    out = Path(args.out) if args.out else Path("runs") / time.strftime("serve-%Y%m%d-%H%M%S")
    log_path = out / "log.jsonl"
    JsonlLog.check_path(log_path)
    panel = load_panel_config(args.panel, net=load_net(NET_FILE))
    if profile is not None:
        from ..profiles.store import panel_config_for

        panel = panel_config_for(profile, panel)
    if args.bites > panel.settings.max_bites:
        raise RobobkError(f"--bites: expected at most the panel's settings.max_bites "
                          f"({panel.settings.max_bites}, the bowl's portions), found {args.bites}")
    voice = _voice(args, panel)         # checked before anything moves
    camera = None
    if args.camera is not None:        # opened first: a bad source is bad input, nothing moves
        from ..vision.sources import open_source

        camera = open_source(args.camera)
    try:
        sock = _bind(args.host, args.http_port)
    except BaseException:
        if camera is not None:
            camera.close()
        raise
    host, port = sock.getsockname()[:2]
    loopback = Guard.is_loopback(args.host)
    token = token_file = None
    if not loopback:                    # kept across runs: a paired device stays paired
        from ..panel.pairing import stored_token

        token, token_file = stored_token(new_token)
    plant = "serial" if args.port else args.plant

    def build():
        asm = assemble(plant=plant, bites=args.bites, port=args.port, scenario=args.scenario,
                       person=args.person, log_path=log_path, camera=not args.no_camera,
                       mouth_open=args.mouth_open, hardware=args.hardware, panel=panel,
                       camera_source=camera, profile=profile)
        return asm

    try:           # the plant is built, stepped and rendered in the loop's own thread
        session = PanelSession.launch(build, panel,
                                      time_scale=args.time_scale if plant != "serial" else 1.0)
    except BaseException:
        sock.close()
        if camera is not None:
            camera.close()
        raise
    asm = session.asm
    from ..profiles.panel import PanelProfiles
    from ..profiles.store import default_db

    session.profiles = PanelProfiles(session, args.profiles or default_db(), profile)
    if voice is not None:
        from ..voice.commands import VoiceCommands, listen

        spotter, chunks, vcfg = voice
        listen(spotter, chunks, VoiceCommands(session, vcfg), on_error=lambda exc: print(
            f"robobk serve: voice commands ended: {exc}", flush=True))
        print(f"robobk serve: voice commands "
              f"{', '.join(repr(c.phrase) for c in vcfg.commands)} from "
              f"{'standard input' if args.voice == '-' else args.voice}", flush=True)
    from ..panel.gate import Gate, gated_h11

    gate = Gate(panel.connections)
    codes = None
    if token is not None:
        from ..panel.pairing import PairingCodes, lan_address, pair_url, qr_terminal

        lan = lan_address(host)
        lan = f"[{lan}]" if ":" in lan else lan
        base = f"http://{lan}:{port}"

        def show(code):
            print(f"robobk serve: pairing code {code} — on the phone scan this QR code, or open "
                  f"{base}/login and type it, or open {pair_url(base, code)}\n"
                  f"{qr_terminal(pair_url(base, code))}", flush=True)
        codes = PairingCodes(show, base)
    app = create_app(session, Guard(token=token, port=port, codes=codes), gate)
    shown = "127.0.0.1" if host in ("0.0.0.0", "::") else host
    shown = f"[{shown}]" if ":" in shown else shown
    print(f"robobk serve: {plant} plant ({asm.mode}), {args.bites} bites, log {log_path}", flush=True)
    if token is None:
        print(f"robobk serve: open http://{shown}:{port}/", flush=True)
    else:
        print(f"robobk serve: pairing token {token} (kept in {token_file}; delete it to unpair "
              f"every device)", flush=True)
        print(f"robobk serve: this machine is {lan} on its network; on this machine open "
              f"http://{shown}:{port}/login#token={token}", flush=True)
    print("robobk serve: Ctrl-C ends the meal (stop, drives off)", flush=True)
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", ws="websockets-sansio",
                                           http=gated_h11(gate), backlog=gate.max_open,
                                           lifespan="on", timeout_graceful_shutdown=2))
    try:
        server.run(sockets=[sock])
    except KeyboardInterrupt:       # uvicorn hands Ctrl-C back once it has shut down
        pass
    finally:
        summary = session.shutdown("robobk serve was stopped")
        session.profiles.record()           # a meal the stop ended goes to the history too
        sock.close()
    print(f"robobk serve: meal ended in {summary['final_place']}, drives "
          f"{'on' if summary['drives_enabled'] else 'off'}, {summary['bites_delivered']} bites, "
          f"log {summary['log']}", flush=True)
    sys.stdout.flush()
    return 0
