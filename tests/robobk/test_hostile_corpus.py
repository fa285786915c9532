"""A generated hostile corpus, run through every command in-process (Build 6 of the report).

Hypothesis mutates the real data files (nets in YAML and PNML, property files, the
supervisor file, scenario, person scripts, hardware options, logs) and builds CTL and MCC
text: huge numbers, NaN/inf, deep nesting, aliases, wrong types, other scripts' digits,
control characters, lone surrogates, names the net lacks.  Each case expects one exact exit
status, from an oracle that does not go through the command: the library's own loader of that
file refuses it (exit 2, one message naming the file, no traceback, no "internal error") or
accepts it (then the command's verdict: check's deadlocks, verify's properties, replay's
result, and a data file of ``robobk run`` reaches the serial port, which a stand-in takes,
so a refusal is seen to come before any port is opened).  The last test runs a slice of the
same corpus in a subprocess under memory and CPU limits.
"""

from __future__ import annotations

import copy
import json
import os
import random
import resource
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from unittest import mock

from petri.errors import PetriError
from petri.io import load_net
from robobk.cli import main
from robobk.errors import RobobkError
from robobk.config.paths import MODELS_DIR
from robobk.plants.ideal import IdealPlant
from robobk.supervisor import Action, JsonlLog, Supervisor
from robobk.supervisor.log import dump_log, read_log

ROOT = Path(__file__).resolve().parents[2]
MCC_DIR = ROOT / "tests" / "data" / "mcc" / "Philosophers-PT-000005"
EXAMPLES = int(os.environ.get("HOSTILE_EXAMPLES", "20"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                    suppress_health_check=list(HealthCheck))

# ------------------------------------------------------------------ hostile values
HOSTILE_SCALARS = [
    float("nan"), float("inf"), float("-inf"), 10**30, -(10**30), 2**63, 2**63 - 1, -1, 0,
    1e308, -0.0, True, None, "", " ", "٣", "X99", "u99", "u8", "X8", "1_000", "0x10",
    "a\x1bb", "a\ud800b", "back */ :: c_code { system(\"id\"); } /* x", "<script>x</script>",
    "é" * 300, "../../etc/passwd", [], {}, [1, [2, [3]]], {"x": {"y": 1}},
]
hostile_scalar = st.sampled_from(HOSTILE_SCALARS) | st.integers() | st.floats() | st.text(max_size=12)
hostile_value = st.recursive(hostile_scalar, lambda inner: st.lists(inner, max_size=3)
                             | st.dictionaries(st.text(max_size=6), inner, max_size=3), max_leaves=8)


def _paths(data, prefix=()):
    yield prefix
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _paths(v, prefix + (i,))


def mutate(data, rnd: random.Random, value):
    """``data`` with one value (or one key) replaced by ``value``, or a key added."""
    data = copy.deepcopy(data)
    paths = list(_paths(data))[1:]
    if not paths:
        return value
    path = rnd.choice(paths)
    parent = data
    for k in path[:-1]:
        parent = parent[k]
    how = rnd.random()
    if how < 0.7:
        parent[path[-1]] = value
    elif isinstance(parent, dict) and how < 0.85:
        parent[str(value)[:20] or "x"] = 1                   # an unknown key
    elif isinstance(parent, list) and how < 0.85:
        parent.append(value)
    else:
        del parent[path[-1]]
    return data


def dump(data) -> str:
    try:
        return yaml.safe_dump(data, allow_unicode=False, sort_keys=False)
    except (yaml.YAMLError, ValueError, OverflowError):
        return json.dumps(data, default=str)            # JSON is YAML too


STRUCTURAL = [
    "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{n}: &{n} [" + ", ".join([f"*{p}"] * 10) + "]\n" for p, n in zip("abcdefg", "bcdefgh")),
    "x: &x [*x]\n", "[" * 2000 + "]" * 2000 + "\n", "{" * 500 + "}" * 500 + "\n", "", "---\n---\n",
    "!!python/object/apply:os.system ['id']\n", "x: " + "9" * 5000 + "\n", "\t: -\n", "- - - -\n",
]


def yaml_texts(base: Path):
    data = yaml.safe_load(base.read_text())
    return st.one_of(
        st.sampled_from(STRUCTURAL),
        st.tuples(st.randoms(use_true_random=False), hostile_value).map(
            lambda rv: dump(mutate(data, rv[0], rv[1]))),
    )


def run_cli(argv, stdout=False):
    """(exit, stderr), or with ``stdout`` (exit, stderr, stdout)."""
    import io
    from contextlib import redirect_stderr, redirect_stdout

    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main([str(a) for a in argv])
    return (code, err.getvalue(), out.getvalue()) if stdout else (code, err.getvalue())


#: what a loader raises for input it refuses (the CLI's exit 2); anything else is a bug
REFUSED = (PetriError, RobobkError, OSError, RecursionError, MemoryError)


def refused(load, *args) -> bool:
    """Whether the library's loader refuses the input (its own verdict, not the command's)."""
    try:
        load(*args)
    except REFUSED:
        return True
    return False


def assert_clean(code, err, argv, expected, names=None):
    """Exit status exactly ``expected``; no traceback; a refusal (2) says why in a message
    that names ``names`` (the file)."""
    assert "Traceback" not in err and "internal error" not in err, (argv, err[-3000:])
    assert code == expected, (argv, code, expected, err[-3000:])
    if code == 2:
        assert err.strip(), argv                           # one message says why
        if names is not None:
            assert names in err, (argv, names, err[-2000:])


class PortReached(RobobkError):
    """Raised by the stand-in serial plant: the command got as far as opening the port."""


def _measured_hardware() -> str:
    """A hardware file as doctor writes it, once per session: a run on a port other than
    ``sim`` requires one (docs/build.md, "Bring-up")."""
    import tempfile

    from tests.measured import measured_hardware_file

    if not _MEASURED:
        _MEASURED.append(measured_hardware_file(tempfile.mkdtemp(prefix="robobk-hw-")))
    return _MEASURED[0]


_MEASURED: list = []


def run_on_stand_in_port(argv) -> tuple[int, str, bool]:
    """``robobk run`` with the serial plant replaced: (exit, stderr, whether it was reached).
    Without ``--hardware`` in ``argv`` the measured hardware file is passed."""
    reached = []
    if "--hardware" not in argv:
        argv = [*argv, "--hardware", _measured_hardware()]

    def plant(*args, **kwargs):
        reached.append(args)
        raise PortReached("the stand-in serial port was reached (the files were accepted)")

    with mock.patch("robobk.plants.serial.SerialPlant", plant):
        code, err = run_cli(argv)
    return code, err, bool(reached)


def assert_refused_before_the_port(argv, name, must_refuse: bool):
    """A data file the loader refuses is refused by ``run`` (2, naming the file) before the
    port; one it accepts goes on to the port unless a later check refuses it, again before
    the port and naming the file."""
    code, err, reached = run_on_stand_in_port(argv)
    assert "Traceback" not in err and "internal error" not in err, (argv, err[-3000:])
    assert code == 2, (argv, code, err[-2000:])
    if must_refuse:
        assert not reached, (argv, "the port was opened for a file the loader refuses")
    if reached:
        assert "stand-in serial port was reached" in err, (argv, err[-2000:])
    else:
        assert name in err, (argv, name, err[-2000:])


def write(tmp: Path, name: str, text) -> Path:
    p = tmp / name
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_bytes(text.encode("utf-8", "surrogatepass"))
    return p


# ------------------------------------------------------------------ nets and properties
@SETTINGS
@given(text=yaml_texts(MODELS_DIR / "feeding.net.yaml"))
def test_nets_in_yaml(tmp_path_factory, text):
    tmp = tmp_path_factory.mktemp("net")
    net = write(tmp, "n.yaml", text)
    check_net(net, "n.yaml", [tmp / "o.pnml", tmp / "o.dot"])


def check_verdict(path) -> int:
    """What ``robobk check PATH --max-states 20000`` must answer, from the library."""
    from petri.errors import StateSpaceLimit
    from robobk.commands.check import summarise

    try:
        net = load_net(path)
        out, _ = summarise(net, 20000)
    except StateSpaceLimit:
        return 3
    except REFUSED:
        return 2
    return 1 if out["bounded"] is False or out["deadlocks"] else 0


def check_net(net, name, exports):
    bad = refused(load_net, net)
    want = check_verdict(net)
    assert not bad or want == 2
    argv = ["check", net, "--max-states", 20000]
    assert_clean(*run_cli(argv), argv, want, name)
    for out in exports:                    # a net that loads is exported; one that does not is not
        argv = ["export", net, out]
        assert_clean(*run_cli(argv), argv, 2 if bad else 0, name)
        assert out.is_file() is not bad


def pnml_texts():
    base = (MODELS_DIR / "feeding.pnml").read_text()
    snippets = st.sampled_from([
        "٣", "-1", "9" * 40, "1e3", "", "\x85", "&#0;", "&#xD800;", "<text>1</text>", "]]>",
        '<type value="reset"/>', "<page id=\"q\">" * 200 + "</page>" * 200,
        '<!DOCTYPE x [<!ENTITY a "aaaa">]>', "\ud800",
    ])

    def mutate_xml(args):
        rnd, snip = args
        cut = [i for i in range(len(base)) if base[i] == ">"]
        i = rnd.choice(cut) + 1
        return base[:i] + snip + base[i:]

    return st.tuples(st.randoms(use_true_random=False), snippets).map(mutate_xml)


@SETTINGS
@given(text=pnml_texts())
def test_nets_in_pnml(tmp_path_factory, text):
    tmp = tmp_path_factory.mktemp("pnml")
    net = write(tmp, "n.pnml", text)
    check_net(net, "n.pnml", [tmp / "o.yaml"])


CTL_TOKENS = ["AG", "EF", "AF", "EG", "AX", "EX", "E[", "A[", " U ", "]", "(", ")", "!", "&", "|",
              "->", "X0", "X8", "X99", "u8", "enabled(", ",", ">=", "<=", "==", "+", "*", "3",
              "9" * 25, "٣", "deadlock", "true", " "]


@SETTINGS
@given(tokens=st.lists(st.sampled_from(CTL_TOKENS), max_size=40),
       deep=st.sampled_from([0, 0, 0, 300, 3000]))
def test_ctl_property_files(tmp_path_factory, tokens, deep):
    tmp = tmp_path_factory.mktemp("ctl")
    formula = "!" * deep + "".join(tokens) if tokens else "X0 >= 1"
    props = write(tmp, "p.yaml", yaml.safe_dump(
        {"properties": [{"id": "P1", "description": "x", "formula": formula}]}))
    from verification.properties import load_properties

    net = load_net(MODELS_DIR / "feeding.net.yaml")
    argv = ["verify", MODELS_DIR / "feeding.net.yaml", "--properties", props, "--out", tmp / "out",
            "--json"]
    if refused(load_properties, props, net):
        assert_clean(*run_cli(argv), argv, 2, "p.yaml")
        return
    code, err, out = run_cli(argv, stdout=True)
    rep = json.loads(out)
    assert_clean(code, err, argv, 0 if rep["all_hold"] else 1)


MCC_TAGS = ["negation", "conjunction", "disjunction", "implication", "equivalence",
            "exclusive-disjunction", "all-paths", "exists-path", "globally", "finally", "next",
            "until", "before", "reach", "is-fireable", "integer-le", "integer-constant",
            "tokens-count", "integer-sum", "deadlock", "true", "bogus"]
mcc_formula = st.recursive(
    st.sampled_from(["<true/>", "<deadlock/>", "<integer-constant>٣</integer-constant>",
                     "<tokens-count><place>think_1</place></tokens-count>",
                     "<is-fireable><transition>nope</transition></is-fireable>",
                     "<integer-constant>" + "9" * 30 + "</integer-constant>", "text"]),
    lambda inner: st.tuples(st.sampled_from(MCC_TAGS), st.lists(inner, max_size=3)).map(
        lambda tc: f"<{tc[0]}>" + "".join(tc[1]) + f"</{tc[0]}>"), max_leaves=10)


@SETTINGS
@given(formulas=st.lists(mcc_formula, max_size=3), deep=st.sampled_from([0, 0, 5000]))
def test_mcc_property_files(tmp_path_factory, formulas, deep):
    tmp = tmp_path_factory.mktemp("mcc")
    (tmp / "model.pnml").write_bytes((MCC_DIR / "model.pnml").read_bytes())
    body = "".join(f"<property><id>p-{i}</id><formula>{f}</formula></property>"
                   for i, f in enumerate(formulas))
    if deep:
        body += ("<property><id>deep</id><formula>" + "<negation>" * deep + "<true/>"
                 + "</negation>" * deep + "</formula></property>")
    write(tmp, "CTLCardinality.xml", f'<property-set xmlns="http://mcc.lip6.fr/">{body}</property-set>')
    from petri.mcc import _check_names, load_properties

    def resolve(path):                     # parsed, and every name one of the model's
        model = load_net(tmp / "model.pnml")
        for prop in load_properties(path):
            _check_names(model, prop, str(tmp))

    argv = ["mcc", tmp, "--examination", "CTLCardinality"]
    bad = refused(resolve, tmp / "CTLCardinality.xml")
    assert_clean(*run_cli(argv), argv, 2 if bad else 0, tmp.name)


# ------------------------------------------------------------------ the robot's data files
@SETTINGS
@given(text=yaml_texts(MODELS_DIR / "supervisor.yaml"))
def test_supervisor_files(tmp_path_factory, text):
    tmp = tmp_path_factory.mktemp("cfg")
    from robobk.feeding.actions import load_feeding_params
    from robobk.safety import load_safety_limits
    from robobk.supervisor import load_config

    cfg = write(tmp, "supervisor.yaml", text)
    bad = any(refused(f, cfg) for f in (load_config, load_feeding_params, load_safety_limits))
    argv = ["run", "--port", tmp / "no-such-tty", "--no-twin", "--config", cfg]
    assert_refused_before_the_port(argv, "supervisor.yaml", bad)


#: hand-written unsafe supervisor files (issue 24's corpus): (what, find, replace, the key the
#: refusal names).  Each is refused by ``robobk run`` with exit 2, naming the key, before the
#: port is opened.
UNSAFE_SUPERVISOR = [
    ("the e-stop becomes a pause", "emergency_label: u8", "emergency_label: u10",
     "supervisor.emergency_label"),
    ("the e-stop mapped to the pause", "estop_pressed: u8", "estop_pressed: u10",
     "supervisor.event_signals.estop_pressed"),
    ("a stall starts the meal", "stall: u8", "stall: u1", "supervisor.event_signals.stall"),
    ("a collision locates the face", "collision: u8", "collision: u4",
     "supervisor.event_signals.collision"),
    ("a keep-out sphere of 10 mm", "keepout_m: 0.02", "keepout_m: 0.01", "safety.keepout_m"),
    ("twice P12's speed near the face", "max_speed_near_face_mps: 0.05",
     "max_speed_near_face_mps: 0.1", "safety.max_speed_near_face_mps"),
    ("a governor faster than P12", "near_face_speed_mps: 0.03", "near_face_speed_mps: 0.2",
     "feeding.near_face_speed_mps"),
    ("P10's bound four times longer", "estop_bound_s: 0.05", "estop_bound_s: 0.2",
     "safety.estop_bound_s"),
    ("an unknown key", "check_invariants: true", "check_invariants: true\n  bogus: 1",
     "supervisor.bogus"),
]


@pytest.mark.parametrize("what, find, replace, key", UNSAFE_SUPERVISOR,
                         ids=[u[0] for u in UNSAFE_SUPERVISOR])
def test_an_unsafe_supervisor_file_is_refused_before_the_port(tmp_path, what, find, replace, key):
    text = (MODELS_DIR / "supervisor.yaml").read_text()
    assert text.count(find) == 1, find
    cfg = write(tmp_path, "supervisor.yaml", text.replace(find, replace))
    argv = ["run", "--port", tmp_path / "tty", "--no-twin", "--config", cfg]
    code, err, reached = run_on_stand_in_port(argv)
    assert (code, reached) == (2, False), (what, code, err)
    assert "supervisor.yaml" in err and f"({key})" in err, (what, err)


def test_the_shipped_files_go_on_to_the_port(tmp_path):
    """The stand-in port is reached with the shipped files: what the corpus sees refused
    is refused for the file, not for the stand-in."""
    code, err, reached = run_on_stand_in_port(["run", "--port", tmp_path / "tty", "--no-twin"])
    assert (code, reached) == (2, True), err
    assert "stand-in serial port was reached" in err


@SETTINGS
@given(text=yaml_texts(MODELS_DIR / "scenario.yaml"))
def test_scenarios(tmp_path_factory, text):
    tmp = tmp_path_factory.mktemp("sc")
    for f in ("arm.yaml", "robobk.urdf", "scene.dmd.yaml", "poses.yaml"):
        (tmp / f).write_bytes((MODELS_DIR / f).read_bytes())
    (tmp / "scene").mkdir()
    for f in (MODELS_DIR / "scene").iterdir():
        (tmp / "scene" / f.name).write_bytes(f.read_bytes())
    from robobk.config.scenario import load_scenario

    sc = write(tmp, "scenario.yaml", text)
    argv = ["run", "--port", tmp / "no-such-tty", "--no-twin", "--scenario", sc]
    assert_refused_before_the_port(argv, "scenario.yaml", refused(load_scenario, sc))


@SETTINGS
@given(text=yaml_texts(ROOT / "firmware" / "hardware.example.yaml"))
def test_hardware_files(tmp_path_factory, text):
    tmp = tmp_path_factory.mktemp("hw")
    from robobk.config.options import load_options

    hw = write(tmp, "hardware.yaml", text)
    argv = ["run", "--port", tmp / "no-such-tty", "--no-twin", "--hardware", hw]
    assert_refused_before_the_port(argv, "hardware.yaml", refused(load_options, hw))


@settings(SETTINGS, max_examples=max(2, EXAMPLES // 4))
@given(text=yaml_texts(MODELS_DIR / "person_estop.yaml"))
def test_person_scripts(tmp_path_factory, text):
    tmp = tmp_path_factory.mktemp("person")
    from robobk.sim.person import load_person

    p = write(tmp, "person_x.yaml", text)
    argv = ["simulate", "--bites", "0", "--no-camera", "--person", p, "--out", tmp / "run"]
    code, err = run_cli(argv)
    if refused(load_person, p):
        assert_clean(code, err, argv, 2, "person_x.yaml")
    else:                                  # accepted: refused only by a check naming the file
        assert_clean(code, err, argv, code if code == 2 else 0, "person_x.yaml")


# ------------------------------------------------------------------ logs
@pytest.fixture(scope="module")
def log_records(tmp_path_factory):
    path = tmp_path_factory.mktemp("log") / "log.jsonl"
    net = load_net(MODELS_DIR / "feeding.net.yaml")
    rnd = random.Random(5)
    sup = Supervisor(net, IdealPlant(), {p.action: Action for p in net.places}, log=JsonlLog(path))
    for _ in range(40):
        sup.post(rnd.choice(list(net.labels)), source="test")
        sup.process()
    sup.close()
    return read_log(path)


@SETTINGS
@given(rv=st.tuples(st.randoms(use_true_random=False), hostile_value),
       raw=st.sampled_from([None, None, b"\xff\xfe", b"[" * 100000, b"{\"kind\":1}", b"1" * 5000]))
def test_logs(tmp_path_factory, log_records, rv, raw):
    tmp = tmp_path_factory.mktemp("jsonl")
    rnd, value = rv
    recs = copy.deepcopy(log_records)
    i = rnd.randrange(len(recs))
    recs[i] = mutate(recs[i], rnd, value)
    if not isinstance(recs[i], dict):
        recs[i] = {"kind": recs[i]}
    p = tmp / "log.jsonl"
    dump_log(recs, p)                                     # re-sealed: replay reads past the chain
    if raw is not None:
        lines = p.read_bytes().split(b"\n")
        lines.insert(rnd.randrange(len(lines)), raw)
        p.write_bytes(b"\n".join(lines))
    from robobk.supervisor.log import read_log as read
    from robobk.supervisor.log import verify_chain

    try:                                   # the library's verdict on the chain, then the records
        want = 1 if not verify_chain(p).ok else (2 if refused(read, p) else None)
    except REFUSED:
        want = 2
    for argv in (["replay", p, "--json"], ["replay", p, "--audit", "--json"]):
        code, err, out = run_cli(argv, stdout=True)
        if want == 2:
            assert_clean(code, err, argv, 2, "log.jsonl")
        elif want == 1:                    # a broken chain is the verdict, before any replay
            assert_clean(code, err, argv, 1)
            assert json.loads(out)["mode"] == "chain", out[:500]
        elif code == 2:
            # records the reader takes but the replay or the audit cannot use (a value of
            # the wrong type, no trajectory): refused with a message and no result
            assert_clean(code, err, argv, 2)
            assert out.strip() == "", (argv, out[:500])
        else:
            assert_clean(code, err, argv, 0 if json.loads(out)["ok"] else 1)


# ------------------------------------------------------------------ flags
#: each is refused (exit 2) by a message naming what was wrong
FLAGS = [(["check", MODELS_DIR / "feeding.net.yaml", "--max-states", v], "--max-states")
         for v in ("٣", "-1", "9" * 30, "1e3")] + [
    (["simulate", "--seed", "-1"], "--seed"), (["simulate", "--bites", "nan"], "--bites"),
    (["run", "--port", "loop://?logging=bogus", "--no-twin"], "loop://?logging=bogus"),
    (["verify", MODELS_DIR / "feeding.net.yaml", "--initial", "X0=٣"], "--initial"),
    (["verify", MODELS_DIR / "feeding.net.yaml", "--initial", "X0=" + "9" * 30], "--initial"),
    (["check", "/dev/zero"], "/dev/zero"), (["check", "/dev/null"], "/dev/null"),
    (["export", MODELS_DIR / "feeding.net.yaml", "/tmp/x.txt"], "/tmp/x.txt"),
    (["replay", "/dev/zero"], "/dev/zero"), (["mcc", "/dev", "-e", "UpperBounds"], "/dev/model.pnml"),
    (["nonsense"], "nonsense"), ([], "usage"),
]


@pytest.mark.parametrize("argv, names", FLAGS, ids=lambda a: " ".join(map(str, a))[:60]
                         if isinstance(a, list) else None)
def test_hostile_flags(argv, names):
    if argv[:1] == ["run"]:
        argv = [*argv, "--hardware", _measured_hardware()]
    assert_clean(*run_cli(argv), argv, 2, names)


def test_a_fifo_never_hangs_a_command(tmp_path):
    fifo = tmp_path / "net.yaml"
    os.mkfifo(fifo)
    for argv in (["check", fifo], ["replay", fifo], ["simulate", "--person", fifo, "--no-camera",
                                                      "--out", tmp_path / "r"]):
        code, err = run_cli(argv)
        assert code == 2 and "FIFO" in err, (argv, err)


# ------------------------------------------------------------------ bounded memory and time
def _limits():
    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))      # 3 GiB of address space
    resource.setrlimit(resource.RLIMIT_CPU, (600, 600))


def test_the_corpus_runs_within_memory_and_cpu_limits():
    if os.environ.get("HOSTILE_EXAMPLES"):
        return                                             # already inside the limited run
    env = {**os.environ, "HOSTILE_EXAMPLES": "4"}
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist",
                        __file__, "-k", "nets or ctl or mcc or logs or supervisor"],
                       cwd=ROOT, env=env, capture_output=True, text=True, preexec_fn=_limits,
                       timeout=1200)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]
