"""The printed parts (robobk parts): closed, on the bed, the same masses in the URDF Drake
loads, and a changed link length carried through parts, URDF and checks.

The CadQuery build is the slow step (about 10-25 s here): it runs once for the module
(``printed``, through the command line) and once for the changed arm; every other test is
fast (data files, the bed check, the committed model's stamp).
"""

import json
import re
import shutil

import numpy as np
import pytest
import trimesh

from robobk.cli import main
from robobk.kinematics import default_arm, load_arm
from robobk.kinematics.arm import MODELS_DIR
from robobk.parts import bill_of_parts
from robobk.parts.build import Part, fits_bed, print_rotation
from robobk.parts.model import PRINTED_DIR, printed_scenario
from robobk.parts.spec import PARTS_FILE, load_parts, model_hash

BED = (220.0, 220.0, 250.0)


@pytest.fixture(scope="module")
def printed(tmp_path_factory):
    out = tmp_path_factory.mktemp("parts")
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["parts", "--out", str(out), "--json"])
    return out, code, json.loads(buf.getvalue())


# ------------------------------------------------------------------ fast
def test_the_committed_printed_model_is_up_to_date_with_the_arm_file():
    stamp = json.loads((PRINTED_DIR / "model.json").read_text())["stamp"]
    assert stamp == model_hash(default_arm().file, PARTS_FILE), \
        "regenerate: robobk parts --out models/printed --model-only"


def test_the_bed_check_turns_a_part_on_the_bed_but_refuses_one_too_large():
    assert fits_bed((215.0, 70.0, 25.0), BED)
    assert fits_bed((70.0, 215.0, 25.0), BED)            # turned a quarter on the bed
    assert not fits_bed((221.0, 10.0, 10.0), BED)
    assert not fits_bed((10.0, 10.0, 251.0), BED)
    assert not fits_bed((200.0, 230.0, 10.0), BED)


def test_a_part_larger_than_the_bed_is_reported_not_fitting():
    pr = load_parts().print
    big = trimesh.creation.box(extents=(300.0, 20.0, 20.0))
    small = trimesh.creation.box(extents=(30.0, 20.0, 20.0))
    rows = bill_of_parts([Part("long_link", "Link_2", "+z", big, print_size_mm=(300.0, 20.0, 20.0)),
                          Part("pad", "Link_2", "+z", small, print_size_mm=(30.0, 20.0, 20.0))],
                         load_parts())["parts"]
    assert [r["fits_bed"] for r in rows] == [False, True]
    assert pr.bed_mm == BED


def test_print_orientation_puts_the_named_axis_up():
    for up in ("+x", "-x", "+y", "-y", "+z", "-z"):
        R = print_rotation(up)
        v = np.zeros(3)
        v["xyz".index(up[1])] = 1.0 if up[0] == "+" else -1.0
        assert np.allclose(R @ v, [0, 0, 1]) and np.isclose(np.linalg.det(R), 1.0)


@pytest.mark.parametrize("edit, expected", [
    ("infill: 0.4", "infill: 1.5"),
    ("tolerance_mm: 0.2", "tolerance_mm: -0.1"),
    ("density_g_cm3: 1.24", "density_g_cm3: 12.4"),
    ("column_diameter_mm: 80.0", "column_diameter_mm: 55.0"),
])
def test_a_bad_parts_file_is_refused_naming_expected_and_found(tmp_path, capsys, edit, expected):
    f = tmp_path / "parts.yaml"
    text = PARTS_FILE.read_text()
    assert edit in text
    f.write_text(text.replace(edit, expected))
    code = main(["parts", "--out", str(tmp_path / "out"), "--parts", str(f)])
    err = capsys.readouterr().err
    assert code == 2
    assert "parts.yaml" in err and "line" in err and "Traceback" not in err
    assert expected.split(": ")[1] in err
    assert not (tmp_path / "out").exists()


def test_motors_that_overlap_on_the_column_are_refused(tmp_path, capsys):
    f = tmp_path / "parts.yaml"
    f.write_text(PARTS_FILE.read_text().replace("centre_mm: 45.0", "centre_mm: 90.0"))
    assert main(["parts", "--out", str(tmp_path / "out"), "--parts", str(f)]) == 2
    assert "belts.J3.centre_mm" in capsys.readouterr().err


# ------------------------------------------------------------------ the build
def test_every_part_is_written_closed_and_fits_the_bed(printed):
    out, code, bill = printed
    assert code == 0
    names = [r["name"] for r in bill["parts"]]
    assert len(names) >= 15 and {"base", "upper_arm", "forearm", "spoon_holder",
                                 "camera_mount", "j2_motor_mount", "belt_tensioner"} <= set(names)
    for name in names:
        m = trimesh.load(out / "stl" / f"{name}.stl")          # what a maker slices
        assert m.is_watertight and m.is_volume, name
        cad = {r["name"]: r for r in bill["parts"]}[name]["cad_volume_cm3"]
        assert m.volume / 1000 == pytest.approx(cad, rel=0.01), name   # the B-rep's volume
        size = m.bounds[1] - m.bounds[0]
        assert fits_bed(size, BED), (name, size)
        assert m.bounds[0][2] == pytest.approx(0.0, abs=1e-6)   # on the bed
        assert (out / "step" / f"{name}.step").stat().st_size > 1000
    assert (out / "assembly.png").stat().st_size > 20_000
    t = bill["total"]
    assert t["mass_g"] == pytest.approx(sum(r["mass_g"] for r in bill["parts"]), abs=0.5)
    assert "| **" in (out / "bill.md").read_text()


def test_the_urdf_masses_are_the_parts_and_the_catalogue_parts(printed):
    out, _, bill = printed
    from verification.model.printed import urdf_inertials

    model = json.loads((out / "model" / "model.json").read_text())
    drake = urdf_inertials(out / "model" / "robobk.urdf")
    p = load_parts()
    catalogue = {"base_link": p.motors["J1"].mass_g + p.bearings["column"].mass_g
                 + p.bearings["idler"].mass_g,
                 "Link_1": p.motors["J2"].mass_g + p.motors["J3"].mass_g + p.bearings["joint"].mass_g,
                 "Link_2": p.bearings["joint"].mass_g, "Link_3": p.motors["J4"].mass_g,
                 "Link_4": p.load_cell.mass_g + p.spoon.mass_g, "Camera_Link": p.camera.mass_g}
    for link, extra in catalogue.items():
        printed_g = sum(r["mass_g"] for r in bill["parts"] if r["link"] == link)
        m, com, I = drake[link]
        assert m * 1000 == pytest.approx(printed_g + extra, abs=0.3), link
        v = model["links"][link]
        assert np.allclose(com, v["com_m"], atol=1e-9)
        assert np.allclose(I, v["inertia_kg_m2"], rtol=1e-6, atol=1e-12)
        assert np.all(np.linalg.eigvalsh(I) > 0)
    # the committed model is what this build writes
    assert (out / "model" / "robobk.urdf").read_text() == (PRINTED_DIR / "robobk.urdf").read_text()


def test_the_printed_model_loads_in_drake_with_convex_collision_pieces():
    from verification.model.scene import ModelScene

    scene = ModelScene(printed_scenario())
    insp = scene.scene_graph.model_inspector()
    shapes = {type(insp.GetShape(g)).__name__
              for b in scene.plant.GetBodyIndices(scene.robot)
              for g in scene.plant.GetCollisionGeometriesForBody(scene.plant.get_body(b))}
    assert "Convex" in shapes
    d, a, b = scene.min_distance(np.radians([0.0, 90.0, 0.0, 0.0]))      # UP: nothing touches
    assert d > 0.001, (d, a, b)


def test_a_changed_link_length_regenerates_parts_urdf_and_checks(tmp_path):
    from robobk.parts import generate
    from verification.model.checks_kinematics import check_kinematics
    from verification.model.scene import ModelScene  # noqa: F401

    text = (MODELS_DIR / "arm.yaml").read_text()
    changed, n = re.subn(r"dh: \{d_mm: -67\.7, a_mm: 120\.0", "dh: {d_mm: -67.7, a_mm: 135.0", text)
    assert n == 1
    f = tmp_path / "arm.yaml"
    f.write_text(changed)
    arm = load_arm(f)
    bill = generate(tmp_path / "out", arm, cad=False, picture=False)
    fore = {r["name"]: r for r in bill["parts"]}["forearm"]
    ref = {r["name"]: r for r in json.loads((PRINTED_DIR / "bill.json").read_text())["parts"]}
    assert max(fore["print_size_mm"]) == pytest.approx(max(ref["forearm"]["print_size_mm"]) + 15.0,
                                                        abs=0.2)
    assert fore["mass_g"] > ref["forearm"]["mass_g"]
    urdf = (tmp_path / "out" / "model" / "robobk.urdf").read_text()
    assert re.search(r'<joint name="Joint_4".*?<origin xyz="0\.0677 0 0\.135"', urdf, re.S)
    assert bill["model"]["stamp"] != json.loads((PRINTED_DIR / "model.json").read_text())["stamp"]
    # the DH model and Drake's model of the regenerated URDF agree; the old URDF does not
    from dataclasses import replace
    sc_new = printed_scenario(tmp_path / "out" / "model")
    poses = {"UP": np.radians([0.0, 90.0, 0.0, 0.0])}
    new = {c.id: c for c in check_kinematics(replace(sc_new, checks=replace(
        sc_new.checks, fk_configurations=300)), arm, poses, 0)}
    assert new["fk.drake_agreement"].passed
    sc_old = printed_scenario()
    old = {c.id: c for c in check_kinematics(replace(sc_old, checks=replace(
        sc_old.checks, fk_configurations=300)), arm, poses, 0)}
    assert not old["fk.drake_agreement"].passed


def test_verify_model_refuses_a_stale_printed_model(tmp_path):
    from verification.model.printed import check_up_to_date

    assert check_up_to_date(PRINTED_DIR, default_arm()).passed
    stale = tmp_path / "printed"
    shutil.copytree(PRINTED_DIR, stale)
    doc = json.loads((stale / "model.json").read_text())
    doc["stamp"] = model_hash(MODELS_DIR / "poses.yaml", PARTS_FILE)     # other files
    (stale / "model.json").write_text(json.dumps(doc))
    c = check_up_to_date(stale, default_arm())
    assert not c.passed and "robobk parts --out" in c.text


def test_the_assembly_check_finds_a_camera_board_too_wide_for_the_arm(tmp_path):
    """At every named pose the printed parts keep clear of each other; a 32 mm camera board
    where camera.yaml mounts it touches the arm (docs/build.md, "Printed parts")."""
    from robobk.config.poses import load_poses
    from verification.model.scene import ModelScene

    poses = load_poses()
    scene = ModelScene(printed_scenario())
    assert min(scene.min_distance(q)[0] for q in poses.values()) >= 0.001
    wide = tmp_path / "printed"
    shutil.copytree(PRINTED_DIR, wide)
    urdf = (wide / "robobk.urdf").read_text()
    urdf, n = re.subn(r'(<collision name="camera_board_box">\s*<origin xyz="[^"]*"/>\s*'
                      r'<geometry><box size=")0\.022 ', r"\g<1>0.032 ", urdf)
    assert n == 1
    (wide / "robobk.urdf").write_text(urdf)
    dmd = (wide / "scene.dmd.yaml").read_text()
    assert "package://robobk/printed/robobk.urdf" in dmd
    (wide / "scene.dmd.yaml").write_text(dmd.replace("package://robobk/printed/robobk.urdf",
                                                     (wide / "robobk.urdf").as_uri()))
    scene = ModelScene(printed_scenario(wide))
    touching = {name: scene.min_distance(q) for name, q in poses.items()
                if scene.min_distance(q)[0] < 0.0005}
    assert touching and all("camera_board_box" in a + b for _, a, b in touching.values())


def test_verify_model_printed_names_a_missing_model(tmp_path, capsys):
    assert main(["verify-model", "--printed", str(tmp_path / "none"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "robobk parts" in err and "none" in err


def test_verify_model_passes_on_the_printed_arm_and_says_what_changed(tmp_path):
    """Done when: every model check (torques, loads, holding, the assembly check along the
    tour and the approach) passes on the committed printed arm, and the report names the
    figures that changed against the hand URDF.  About 15 s: the whole verification."""
    from verification.model import run_model_verification

    import io
    assert run_model_verification(tmp_path, printed=PRINTED_DIR, plots=False,
                                  stream=io.StringIO()) == 0
    report = json.loads((tmp_path / "model-report.json").read_text())
    by = {c["id"]: c for c in report["checks"]}
    assert "urdf.matches_seed" not in by
    for cid in ("printed.up_to_date", "printed.inertia_from_cad", "collision.tour",
                "collision.feeding", "load.drake_margins", "load.drives_off_holding"):
        assert by[cid]["passed"], cid
    text = by["printed.vs_hand"]["text"]
    assert "Link_1" in text and "42BYGH47" in text and "J2 peak torque" in text
    assert "largest payload" in text
