"""The mutation check: every mutation of the catalogue (``tests/mutations/*.yaml``) is killed.

For each entry (one parametrised case, so pytest-xdist spreads them over its workers) the
repository's files are copied to a temporary directory, the entry's ``find`` text is
replaced by its ``replace`` text, and the entry's ``kills`` tests run there (cwd and
PYTHONPATH at the copy).  At least one of them must FAIL: a collection error, a fixture
error or a timeout is not a kill.  The kills tests pass on the unmutated code because they
are ordinary tests of the suite (``make test`` runs them; the catalogue check below makes
sure each one is a collected, unskipped test).  docs/safety-case.md, "The mutation check".
"""

from __future__ import annotations

import ast
import fcntl
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from . import mutations as catalogue

ROOT = Path(__file__).resolve().parents[1]
#: never copied when the tree is walked (no git): environments, results, build products
SKIP_DIRS = {".git", ".venv", "runs", "build", "__pycache__", ".pytest_cache", ".hypothesis",
             "out", "reports", "verification-report"}
#: one mutation's tests may take this long (wall time) before the run counts as not killed
TIMEOUT_S = 300

MUTATIONS = catalogue.load()


def repo_files(root: Path = ROOT) -> list[str]:
    """The repository's files, relative: ``git ls-files`` (tracked, plus new files git does
    not ignore) when ``root`` is a git checkout, else a walk without environments and build
    products."""
    if (root / ".git").exists() and shutil.which("git"):
        r = subprocess.run(["git", "-C", str(root), "ls-files", "-z", "--cached", "--others",
                            "--exclude-standard"], capture_output=True)
        if r.returncode == 0:
            return sorted({n for n in r.stdout.decode("utf-8", "surrogateescape").split("\0") if n})
    out = []
    for d, dirs, names in os.walk(root):
        dirs[:] = [x for x in dirs if x not in SKIP_DIRS and not x.endswith(".egg-info")]
        links = [x for x in dirs if os.path.islink(os.path.join(d, x))]   # robobk/models
        dirs[:] = [x for x in dirs if x not in links]
        out += [os.path.relpath(os.path.join(d, n), root) for n in names + links
                if not n.endswith(".pyc")]
    return sorted(out)


def copy_tree(dest: Path, root: Path = ROOT) -> Path:
    """A copy of the repository's files in ``dest`` (symbolic links kept, times preserved),
    the virtualenv linked, and the firmware's built objects copied when they exist, so
    make rebuilds only what a mutation touched."""
    for name in repo_files(root):
        src, dst = root / name, dest / name
        if not (src.is_file() or src.is_symlink()):
            continue                                   # deleted but still tracked
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():
            os.symlink(os.readlink(src), dst)
        else:
            shutil.copy2(src, dst)
    if (root / ".venv").exists() and not (dest / ".venv").exists():
        os.symlink(os.path.realpath(root / ".venv"), dest / ".venv")
    build = root / "firmware" / "build"
    if (build / "robobk.elf").is_file() and (dest / "firmware").is_dir():
        with open(build / ".make.lock", "a") as lock:   # the lock every make takes
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                shutil.copytree(build, dest / "firmware" / "build", symlinks=True,
                                ignore=shutil.ignore_patterns(".make.lock", "fuzz", "host",
                                                              "arduino"))
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)
    return dest


def apply(m: catalogue.Mutation, tree: Path) -> None:
    p = tree / m.get("file")
    text = p.read_text(encoding="utf-8")
    assert text.count(m.get("find")) == 1, m.where()
    text = text.replace(m.get("find"), m.get("replace"))
    if p.suffix == ".py":
        # a mutation that does not compile would "fail" every test that imports it
        try:
            compile(text, str(p), "exec")
        except SyntaxError as exc:
            pytest.fail(f"{m.where()}: the mutated {m.get('file')} does not compile: {exc}",
                        pytrace=False)
    p.write_text(text, encoding="utf-8")
    os.utime(p)                       # newer than any object built from it


def run_tests(tree: Path, nodes: list[str], timeout: float = TIMEOUT_S) -> dict:
    """Run ``nodes`` in ``tree``; the counts from its JUnit report and the output's tail."""
    junit = tree / ".mutation-junit.xml"
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTEST_XDIST", "PYTEST_CURRENT"))}
    env["PYTHONPATH"] = str(tree)
    cmd = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
           "--hypothesis-seed=0", f"--junitxml={junit}", *nodes]
    proc = subprocess.Popen(cmd, cwd=tree, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        timed_out = False
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)            # the tests' simulators too
        out, _ = proc.communicate()
        timed_out = True
    res = {"failed": 0, "errors": 0, "skipped": 0, "passed": 0, "timed_out": timed_out,
           "returncode": proc.returncode, "tail": out[-3000:]}
    if junit.is_file():
        for case in ET.parse(junit).getroot().iter("testcase"):
            tags = {c.tag for c in case}
            if "failure" in tags:
                res["failed"] += 1
            elif "error" in tags:
                res["errors"] += 1
            elif "skipped" in tags:
                res["skipped"] += 1
            else:
                res["passed"] += 1
    return res


def _decorators(path: Path, name: str) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for n in tree.body:
        if isinstance(n, ast.FunctionDef) and n.name == name:
            return [ast.unparse(d) for d in n.decorator_list]
    return []


# ------------------------------------------------------------------ the catalogue itself
def test_the_catalogue_is_well_formed():
    assert catalogue.files(), "no tests/mutations/*.yaml"
    found = [p for m in MUTATIONS for p in catalogue.problems(m)] + catalogue.duplicate_ids(MUTATIONS)
    assert found == [], "\n".join(found)


def test_every_kills_test_runs_unmutated_in_the_normal_suite():
    """A kill means something only if the test passes on the real code: each kills test is
    a test ``make test`` runs (under tests/, neither skipped nor expected to fail), so the
    suite fails if it does not pass."""
    make = (ROOT / "Makefile").read_text()
    cmd = re.search(r"^test:.*\n\t(.+)$", make, re.M).group(1)
    args = shlex.split(cmd.split(" pytest ", 1)[1])
    assert "tests" in args, cmd
    assert not [a for a in args if a.split("=")[0] in ("-k", "-m", "--deselect", "--ignore",
                                                         "--ignore-glob", "-x", "--lf")], cmd
    bad = []
    for m in MUTATIONS:
        for node in m.get("kills") or []:
            mm = catalogue.NODE.match(node) if isinstance(node, str) else None
            if not mm or not (ROOT / mm.group(1)).is_file():
                continue                                   # test_the_catalogue_is_well_formed
            decos = _decorators(ROOT / mm.group(1), mm.group(2))
            if any(re.search(r"\b(skip|skipif|xfail)\b", d) for d in decos):
                bad.append(f"{m.where()}: {node} is marked {decos}")
    assert bad == [], "\n".join(bad)


def test_a_copy_runs_its_own_code(tmp_path):
    """The copy's packages, not the installed ones, are what its tests import."""
    tree = copy_tree(tmp_path / "tree")
    env = {**os.environ, "PYTHONPATH": str(tree)}
    r = subprocess.run([sys.executable, "-c", "import petri, robobk, verification, tests; "
                        "print(petri.__file__, robobk.__file__, verification.__file__, tests.__file__)"],
                       cwd=tree, env=env, capture_output=True, text=True, check=True)
    for f in r.stdout.split():
        assert Path(f).resolve().is_relative_to(tree.resolve()), r.stdout
    assert (tree / "robobk" / "models").is_symlink()
    # without git (the copy has none) the walk finds the same files
    assert not (tree / ".git").exists()
    assert set(repo_files(tree)) == {n for n in repo_files() if os.path.lexists(ROOT / n)}
    assert (tree / "tests" / "mutations").is_dir() and (tree / "Makefile").is_file()


def test_a_surviving_mutation_is_reported(tmp_path):
    """The runner itself can fail: a mutation its tests do not see is not counted as killed,
    nor is one that only breaks the tests' collection."""
    tree = copy_tree(tmp_path / "tree")
    node = "tests/safety/test_safety_properties.py::test_a_sound_sample_violates_nothing"
    comment = catalogue.Mutation(Path("x.yaml"), 0, {
        "file": "robobk/safety.py", "find": '__all__ = ["SafetyLimits"',
        "replace": '# a comment changes nothing\n__all__ = ["SafetyLimits"'})
    apply(comment, tree)
    r = run_tests(tree, [node])
    assert (r["failed"], r["passed"]) == (0, 1), r
    broken = catalogue.Mutation(Path("x.yaml"), 0, {
        "file": "robobk/safety.py", "find": "# a comment changes nothing",
        "replace": "raise ImportError('mutated')"})
    apply(broken, tree)
    r = run_tests(tree, [node])
    assert r["failed"] == 0 and r["errors"] >= 1 and r["passed"] == 0, r
    # a mutation that is not Python is refused before any test runs
    with pytest.raises(pytest.fail.Exception, match="does not compile"):
        apply(catalogue.Mutation(Path("x.yaml"), 0, {
            "file": "robobk/safety.py", "find": "raise ImportError('mutated')",
            "replace": "def ("}), tree)


# ------------------------------------------------------------------ one case per mutation
@pytest.mark.parametrize("m", MUTATIONS, ids=[m.id for m in MUTATIONS])
def test_the_mutation_is_killed(m, tmp_path):
    bad = catalogue.problems(m)
    assert bad == [], "\n".join(bad)
    tree = copy_tree(tmp_path / "tree")
    apply(m, tree)
    r = run_tests(tree, m.get("kills"))
    if r["failed"] == 0:
        why = (f"timed out after {TIMEOUT_S} s" if r["timed_out"] else
               f"{r['passed']} passed, {r['errors']} errors, {r['skipped']} skipped, exit "
               f"{r['returncode']}")
        pytest.fail(f"mutation {m.id} SURVIVED ({m.where()}): {m.get('mechanism')}\n"
                    f"  file {m.get('file')}; kills {m.get('kills')}: {why}\n"
                    f"--- output tail ---\n{r['tail']}", pytrace=False)
