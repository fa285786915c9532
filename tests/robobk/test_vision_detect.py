"""The detectors on pixels: faces in real photographs, food in a bowl, filtering, sources."""

from __future__ import annotations

import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from robobk.cli import main
from robobk.plants import CameraFrame
from robobk.vision.camera import load_camera
from robobk.vision.face import Face, MeshFaceDetector, HaarFaceDetector
from robobk.vision.food import find_food
from robobk.vision.sources import CameraError, FolderSource, StreamWatch, open_source
from robobk.vision.tracking import FaceTrack, TrackParams

SKDATA = Path(__import__("skimage").__file__).parent / "data"
ASTRONAUT_MOUTH = (222.5, 145.0)        # labelled by hand in skimage's astronaut.png (512 × 512)


def test_detect_finds_the_astronaut_and_nothing_in_a_cup(capsys, tmp_path):
    code = main(["vision", "detect", str(SKDATA / "astronaut.png"), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and len(out["faces"]) == 1
    f = out["faces"][0]
    assert set(f) >= {"box", "mouth", "mouth_open", "confidence", "distance_m"}
    assert math.dist(f["mouth"], ASTRONAUT_MOUTH) < 0.15 * f["box"][2]
    assert main(["vision", "detect", str(SKDATA / "coffee.png"), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["faces"] == []
    junk = tmp_path / "junk.png"
    junk.write_bytes(b"not a png")
    assert main(["vision", "detect", str(junk)]) == 2
    err = capsys.readouterr().err
    assert "junk.png" in err and "Traceback" not in err


def test_haar_and_mesh_agree_on_the_face_box():
    img = cv2.cvtColor(cv2.imread(str(SKDATA / "astronaut.png")), cv2.COLOR_BGR2RGB)
    mesh = MeshFaceDetector().detect(img, fx=500.0)[0]
    haar = HaarFaceDetector().detect(img, fx=500.0)[0]
    assert math.dist(mesh.mouth, haar.mouth) < 0.25 * haar.box[2]
    # the pinhole distance scales with the focal length; the seed's formula does not
    far = MeshFaceDetector().detect(img, fx=1000.0)[0]
    assert far.distance_m == pytest.approx(2 * mesh.distance_m, rel=1e-6)


def test_mouth_open_ratio_tells_the_two_face_textures_apart():
    scene = Path(__file__).resolve().parents[2] / "models" / "scene"
    det = MeshFaceDetector()
    ratios = {}
    for name in ("face_closed", "face_open"):
        img = cv2.cvtColor(cv2.imread(str(scene / f"{name}.png")), cv2.COLOR_BGR2RGB)
        det.reset()
        (f,) = det.detect(img)
        ratios[name] = f.mouth_ratio
        assert f.mouth_open is (name == "face_open")
    assert ratios["face_open"] > 2 * ratios["face_closed"]


def test_food_is_found_inside_the_predicted_bowl_only():
    from robobk.vision.camera import CameraModel
    cam = CameraModel(160, 120, 100.0, 100.0, 80.0, 60.0)
    X_WC = np.diag([1.0, -1.0, -1.0, 1.0])
    X_WC[2, 3] = 0.4                                   # 0.4 m above the bowl, looking down
    img = np.full((120, 160, 3), 235, np.uint8)
    img[:, :20] = (200, 120, 30)                       # coloured, but outside the bowl
    assert not find_food(img, cam, X_WC, (0.0, 0.0, 0.0), 0.05).present
    img[60:68, 82:90] = (220, 150, 40)                 # food inside the rim, centroid (85.5, 63.5)
    det = find_food(img, cam, X_WC, (0.0, 0.0, 0.0), 0.05)
    assert det.present and det.fraction > 0.05
    assert det.scoop_W[0] == pytest.approx((85.5 - 80) / 100 * 0.4, abs=0.002)
    assert det.scoop_W[1] == pytest.approx(-(63.5 - 60) / 100 * 0.4, abs=0.002)


def test_track_confirms_consistent_faces_and_rejects_implausible_ones():
    tr = FaceTrack(TrackParams(confirm_frames=3, max_jump_px=50, min_distance_m=0.1, max_distance_m=1.0))
    face = lambda u, d=0.3: Face((0, 0, 80, 80), (u, 100.0), 0.9, distance_m=d)  # noqa: E731
    assert [tr.update([face(100)], t) is not None for t in (0.0, 0.1, 0.2)] == [False, False, True]
    assert tr.update([face(300)], 0.3) is None                     # jumped 200 px
    assert tr.update([face(105, d=0.02)], 0.4) is None              # too near to be real
    assert tr.rejected == 2
    assert tr.update([face(110)], 0.5) is not None                  # the track survived the gap
    assert tr.update([], 1.2) is None and not tr.confirmed          # lost after lost_s


def test_stream_watch_reports_stale_and_frozen_streams():
    img = np.zeros((8, 8, 3), np.uint8)
    w = StreamWatch(stale_s=0.5)
    assert w.check(CameraFrame(0.0, img), 0.0) is None
    assert w.check(CameraFrame(0.0, img), 0.4) is None
    assert w.check(CameraFrame(0.0, img), 0.6) == "stale"
    w = StreamWatch(stale_s=0.5)
    for t in (0.0, 0.3, 0.6):
        r = w.check(CameraFrame(t, img), t)
    assert r == "frozen"
    w = StreamWatch(stale_s=0.5)
    for k, t in enumerate((0.0, 0.3, 0.6, 0.9)):
        r = w.check(CameraFrame(t, img + k), t)
    assert r is None


def test_sources_replay_a_folder_with_its_truth_and_refuse_what_cannot_open(tmp_path):
    for i in range(3):
        cv2.imwrite(str(tmp_path / f"f{i}.png"), np.full((10, 12, 3), 40 * i, np.uint8))
    (tmp_path / "truth.jsonl").write_text("\n".join(json.dumps({"i": i}) for i in range(3)))
    src = open_source(tmp_path, fps=5.0)
    assert isinstance(src, FolderSource)
    frames = [src.read() for _ in range(4)]
    assert frames[3] is None and [f.truth["i"] for f in frames[:3]] == [0, 1, 2]
    assert frames[2].time == pytest.approx(0.4) and frames[1].image.shape == (10, 12, 3)
    with pytest.raises(CameraError, match="cannot be opened|no such"):
        open_source(str(tmp_path / "missing.mp4"))
    with pytest.raises(CameraError, match="cannot be opened"):
        open_source("/dev/robobk-no-such-camera")


def test_an_external_camera_that_stops_is_the_fault_camera_lost(tmp_path):
    from robobk.plants.ideal import IdealPlant
    from robobk.vision.sources import ExternalCamera

    for i in range(3):
        cv2.imwrite(str(tmp_path / f"f{i}.png"), np.full((8, 8, 3), 50 * i, np.uint8))
    plant = ExternalCamera(IdealPlant(), FolderSource(tmp_path), stale_s=0.5)
    seen = []
    for _ in range(12):
        f = plant.camera_frame()
        seen.append(None if f is None else f.time)
        plant.advance(0.1)
    names = [e.name for e in plant.events()]
    assert names.count("camera_lost") == 1            # once, after the recording ran out
    assert seen[:3] == [pytest.approx(0.0), pytest.approx(0.1), pytest.approx(0.2)]
    assert seen[-1] == pytest.approx(0.2)              # the last frame stays, restamped never
    assert plant.drives_enabled                         # everything else is the plant's


def test_a_low_face_mesh_score_is_no_detection(monkeypatch):
    """BlazeFace boxes the astronaut, but when the face mesh scores the crop below
    ``min_mesh_score`` (it does not see a face there) nothing is detected: not from the
    tracked crop of the frame before, and not from a box."""
    img = cv2.cvtColor(cv2.imread(str(SKDATA / "astronaut.png")), cv2.COLOR_BGR2RGB)
    det = MeshFaceDetector()
    (face,) = det.detect(img)                          # a real face: found, and tracked
    assert face.confidence >= det.p.min_mesh_score and len(det._last_rois) == 1
    boxes = MeshFaceDetector._boxes
    real = MeshFaceDetector._mesh_at
    # the tracked crop alone (BlazeFace sees nothing): the mesh's score decides
    monkeypatch.setattr(MeshFaceDetector, "_boxes", lambda self, *a: [])
    (again,) = det.detect(img)                         # kept by its own mesh score
    assert again.confidence >= det.p.min_mesh_score and len(det._last_rois) == 1
    monkeypatch.setattr(MeshFaceDetector, "_mesh_at",
                        lambda self, *a: (real(self, *a)[0], 0.9 * self.p.min_mesh_score))
    assert det.detect(img) == [] and det._last_rois == []
    # a box alone (nothing tracked): the mesh's score decides
    monkeypatch.setattr(MeshFaceDetector, "_boxes", boxes)
    det.reset()
    assert det.detect(img) == [] and det._last_rois == []
    assert len(det._boxes(img)) >= 1                   # BlazeFace alone still boxes it


def _huge_png(path, side=16000):
    """A valid grayscale PNG of side × side pixels: about 250 kB on disk, 256 MB decoded."""
    import struct
    import zlib

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    z = zlib.compressobj(9)
    row = b"\x00" * (side + 1)
    idat = b"".join(z.compress(row) for _ in range(side)) + z.flush()
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", side, side, 8, 0, 0, 0, 0))
                     + chunk(b"IDAT", idat) + chunk(b"IEND", b""))
    return path


@pytest.mark.parametrize("reader", ["vision detect", "camera folder", "calibrate"])
def test_an_image_beyond_the_pixel_budget_is_refused_before_it_is_decoded(tmp_path, reader):
    import os
    import subprocess
    import sys

    # a process's own peak memory is read from /proc (Linux): no such file fails, never skips
    assert Path("/proc/self/status").exists(), "/proc/self/status is needed to read peak memory"
    folder, small = tmp_path / "frames", tmp_path / "small"
    folder.mkdir()
    small.mkdir()
    png = _huge_png(folder / "big.png")
    assert png.stat().st_size < 1_000_000
    tiny = small / "tiny.png"
    cv2.imwrite(str(tiny), np.full((48, 64, 3), 128, np.uint8))
    root = Path(__file__).resolve().parents[2]

    def run(folder, png):
        """The command on ``png`` (in ``folder``): its exit code, stderr and peak resident kB."""
        argv = {"vision detect": ["vision", "detect", str(png)],
                "camera folder": ["vision", "live", "--camera", str(folder), "--max-frames", "1"],
                "calibrate": ["calibrate", "intrinsics", "--board", "9x6", "--square", "0.025",
                              "--out", str(folder / "cam.yaml"), str(png)]}[reader]
        # the peak of this process's own memory (VmHWM): ru_maxrss would also count the
        # memory of the process that started it (Linux keeps it across fork and exec)
        code = ("import sys; from robobk.cli import main; c = main(sys.argv[1:]); "
                "hwm = [l.split()[1] for l in open('/proc/self/status') if l.startswith('VmHWM:')]; "
                "sys.stderr.write('maxrss_kb=%s' % hwm[0]); sys.exit(c)")
        r = subprocess.run([sys.executable, "-c", code, *argv], cwd=root, capture_output=True,
                           text=True, timeout=300, env={**os.environ, "PYTHONPATH": str(root)})
        err, _, rss = r.stderr.rpartition("maxrss_kb=")
        assert rss.strip().isdigit(), r.stderr
        return r.returncode, err, int(rss)

    code, err, rss = run(folder, png)
    assert code == 2, err
    assert "big.png" in err and "at most 33177600 pixels" in err and "16000 x 16000" in err, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    # the same command on a tiny image (read, decoded, worked on) is the baseline: decoding
    # the huge one would add 256 MB on top of it
    _, tiny_err, base = run(small, tiny)
    assert "Traceback" not in tiny_err, tiny_err
    assert rss < base + 128 * 1024, f"peak memory {rss // 1024} MB, {base // 1024} MB on a tiny image"


def test_read_image_checks_the_header_before_decoding(tmp_path):
    from robobk.errors import RobobkError
    from robobk.vision.imageio import MAX_IMAGE_PIXELS, read_image

    png = _huge_png(tmp_path / "big.png")
    with pytest.raises(RobobkError, match=r"at most 33177600 pixels.*16000 x 16000"):
        read_image(png, cv2.IMREAD_GRAYSCALE)
    ok = tmp_path / "ok.png"
    cv2.imwrite(str(ok), np.zeros((4320, 7680), np.uint8))       # the budget itself: read
    assert read_image(ok, cv2.IMREAD_GRAYSCALE).shape == (4320, 7680) and 7680 * 4320 == MAX_IMAGE_PIXELS
    with pytest.raises(RobobkError, match="a regular file"):
        read_image("/dev/zero")
