"""Registration's interfaces (issue 12.3-12.5): ``fxtex synth --pose-sigma`` keeps the true poses,
``write_opk`` gives the Omega-Phi-Kappa file back, ``fxtex register`` writes refined orientations
that load_scene reads, ``fxtex bake --exterior / --no-register`` and report.json's record, the
render farm's registration phase (computed once, reused on resume, redone when an orientation
changes; pages bit-identical however the city is split).

The fit itself is reg-core's (fxtex.registration.fit); most tests here replace it by a fake that
"refines" every photo to its true pose from the synthetic truth, so that they check the plumbing
whatever state the fit is in. ``test_real_fit_runs_through_the_farm`` runs the real one."""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("cv2")

import fxtex  # noqa: E402
from fxtex import farm  # noqa: E402
from fxtex.camera import ExteriorOrientation, opk_from_rotation  # noqa: E402
from fxtex.cli import commands as cli_commands  # noqa: E402
from fxtex.cli.main import main  # noqa: E402
from fxtex.errors import SceneError  # noqa: E402
from fxtex.farm import manifest as farm_manifest  # noqa: E402
from fxtex.farm import registration as farm_registration  # noqa: E402
from fxtex.registration import fit  # noqa: E402
from fxtex.registration.apply import apply_exterior_file, apply_registration  # noqa: E402
from fxtex.registration.result import PhotoRegistration, RegistrationResult  # noqa: E402
from fxtex.scene.formats.opk import read_opk, write_opk  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.settings import BakeSettings  # noqa: E402
from fxtex.synth import SynthSpec, load_truth, write_synthetic_scene  # noqa: E402

#: a tiny city: 2 buildings, 4 photos of 320 x 240, published poses off by 0.3 m / 0.02 deg,
#: photo 1 (OBL_E01) off by 5 m / 1 deg
SPEC = SynthSpec(n_buildings=2, width=320, height=240, photos_per_direction=1, supersample=1, seed=3,
                 position_noise_m=0.3, angle_noise_deg=0.02, gross_error_photo=1)
MODEL_FILES = ("model.obj", "model.mtl", "model.glb")


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    root = tmp_path_factory.mktemp("register") / "city"
    write_synthetic_scene(root, SPEC)
    return root


@pytest.fixture
def scene_copy(city, tmp_path):
    """A copy of the city that a test may change."""
    dst = tmp_path / "city"
    shutil.copytree(city, dst)
    return dst


@pytest.fixture
def fake_fit(city, monkeypatch):
    """fit.register replaced by a deterministic fake: every photo "refined" to its true pose, those
    named in ``refuse`` kept published (refused after 4 iterations), those in ``untried`` too (0
    iterations: not fitted); ``calls`` counts the fits."""
    truth = load_truth(city)

    class Fake:
        calls = 0
        refuse: set = set()
        untried: set = set()

        def __call__(self, scene, settings=None, *, progress=None):
            Fake.calls += 1
            photos = []
            for p in scene.photos:
                t = truth.true_exteriors[p.id]
                kept = p.id not in self.refuse | self.untried
                ref = ExteriorOrientation(t.position, t.rotation) if kept else p.exterior
                d_ang = np.subtract(opk_from_rotation(ref.rotation), opk_from_rotation(p.exterior.rotation))
                why = "" if kept else ("too few model edges" if p.id in self.untried else "would move more than the cap")
                photos.append(PhotoRegistration(p.id, p.exterior, ref, tuple(ref.position - p.exterior.position),
                                                tuple(d_ang), 2.5, 0.2 if kept else float("nan"), kept, why,
                                                0 if p.id in self.untried else 4))
            return RegistrationResult(photos, 0.01, {"fake": True})

    fake = Fake()
    monkeypatch.setattr(fit, "register", fake)
    return fake


def model_bytes(out: Path) -> dict[str, bytes]:
    names = list(MODEL_FILES) + sorted(p.name for p in out.glob("atlas_*.png"))
    return {n: (out / n).read_bytes() for n in names}


def report(out: Path) -> dict:
    return json.loads((out / "report.json").read_text())


# --------------------------------------------------------------------------- synth


def test_synth_perturbs_the_published_poses_and_keeps_the_true_ones(city):
    truth = load_truth(city)
    published = {r.photo_id: r for r in read_opk(city / "exterior.txt")}
    assert list(published) == list(truth.true_exteriors)
    shifts, turns = {}, {}
    for pid, true in truth.true_exteriors.items():
        pub = truth.published_exteriors[pid]
        assert np.abs(published[pid].position - pub.position).max() < 1e-9      # exterior.txt = the perturbed pose
        assert np.abs(published[pid].rotation - pub.rotation).max() < 1e-12
        shifts[pid] = float(np.linalg.norm(pub.position - true.position))
        turns[pid] = float(np.degrees(np.arccos(np.clip((np.trace(pub.rotation @ true.rotation.T) - 1) / 2, -1, 1))))
    assert truth.gross_error_photo == "OBL_E01"
    normal = [p for p in shifts if p != "OBL_E01"]
    assert all(0.0 < shifts[p] < 1.5 and 0.0 < turns[p] < 0.1 for p in normal), (shifts, turns)
    assert 3.5 < shifts["OBL_E01"] < 6.5 and 0.9 < turns["OBL_E01"] < 1.1          # 5 m + noise, 1 deg + noise
    spec = json.loads((city / "truth" / "truth.json").read_text())["spec"]
    assert (spec["position_noise_m"], spec["angle_noise_deg"], spec["gross_error_photo"]) == (0.3, 0.02, 1)


def test_synth_cli_pose_options(tmp_path, monkeypatch, capsys):
    seen = {}
    monkeypatch.setattr(cli_commands, "write_synthetic_scene", lambda out, spec, **kw: seen.update(spec=spec) or out)
    assert main(["synth", str(tmp_path / "x"), "--pose-sigma", "0.3,0.02", "--gross-error", "2"]) == 0
    spec = seen["spec"]
    assert (spec.position_noise_m, spec.angle_noise_deg, spec.gross_error_photo) == (0.3, 0.02, 2)
    assert main(["synth", str(tmp_path / "x"), "--pose-sigma", "0.3"]) == 2
    assert "--pose-sigma" in capsys.readouterr().err
    with pytest.raises(ValueError, match="gross_error_photo"):
        SynthSpec(photos_per_direction=1, gross_error_photo=4)


def test_synth_is_unchanged_without_the_options():
    """The new spec fields stay out of truth.json at their defaults (old scenes byte for byte)."""
    from fxtex.synth import truth as synth_truth

    assert synth_truth._SPEC_OMITTED_AT_DEFAULT == {f: getattr(SynthSpec(), f) for f in synth_truth._SPEC_OMITTED_AT_DEFAULT}


# --------------------------------------------------------------------------- write_opk


def test_write_opk_round_trips_and_keeps_the_layout(city, tmp_path):
    src = (city / "exterior.txt").read_text().splitlines()
    recs = read_opk(city / "exterior.txt")
    # a template as real files come: CRLF, a blank line, an extra comment, a 7-field line, space-separated line
    r3 = recs[3]
    seven = " ".join([r3.photo_id] + [f"{x:.4f}" for x in r3.position] + [f"{a:.10f}" for a in (r3.omega, r3.phi, r3.kappa)])
    template = tmp_path / "in.txt"
    template.write_bytes(("\r\n".join(src[:2] + ["", "# exported by hand"] + src[2:5] + [seven]) + "\r\n").encode())
    recs = read_opk(template)
    moved = {r.photo_id: ExteriorOrientation(r.position + [0.123456789, -0.5, 0.25],
                                             ExteriorOrientation.from_opk([0, 0, 0], r.omega + 0.01, r.phi - 0.02,
                                                                          r.kappa + 0.03).rotation)
             for r in recs}
    out = write_opk(tmp_path / "out.txt", moved, template=template)
    text = out.read_bytes().decode()
    lines, tlines = text.split("\r\n"), template.read_bytes().decode().split("\r\n")
    assert len(lines) == len(tlines) and lines[:4] == tlines[:4]                    # header, blank, comment kept
    assert [len(ln.split("\t")) for ln in lines[4:7]] == [16, 16, 16] and len(lines[7].split(" ")) == 7
    back = read_opk(out)
    assert [b.photo_id for b in back] == [r.photo_id for r in recs]
    for b in back:
        want = moved[b.photo_id]
        assert np.abs(b.position - want.position).max() <= 1e-9
        assert np.abs(b.rotation - want.rotation).max() <= (1e-15 if b.photo_id != r3.photo_id else 1e-11)
        assert np.allclose((b.omega, b.phi, b.kappa), opk_from_rotation(want.rotation), atol=1e-10)
    # unchanged orientations: read back as read (to the printed precision)
    same = read_opk(write_opk(tmp_path / "same.txt", {r.photo_id: r.exterior for r in recs}, template=template))
    for a, b in zip(recs, same):
        assert np.abs(a.position - b.position).max() <= 1e-9 and np.abs(a.rotation - b.rotation).max() <= 1e-11
    # no template: Metashape's header and 16 fields; a PhotoID the template lacks is an error, nothing written
    plain = read_opk(write_opk(tmp_path / "plain.txt", moved))
    assert len(plain) == len(moved)
    with pytest.raises(SceneError, match="no camera line of photo 'nope'"):
        write_opk(tmp_path / "bad.txt", {"nope": recs[0].exterior}, template=template)
    assert not (tmp_path / "bad.txt").exists() and not list(tmp_path.glob(".bad.txt.tmp-*"))


# --------------------------------------------------------------------------- API and fxtex register


def test_apply_registration_gives_a_new_scene(city, fake_fit):
    scene = load_scene(city)
    assert fxtex.register is not None
    result = fit.register(scene)
    refined = apply_registration(scene, result)
    truth = load_truth(city)
    for p, q in zip(scene.photos, refined.photos):
        assert np.array_equal(q.exterior.position, truth.true_exteriors[p.id].position)
        assert not np.array_equal(p.exterior.position, q.exterior.position)       # the input scene unchanged
    assert refined.registration["source"] == "fit" and refined.registration["photos_refused"] == []
    assert refined.buildings is scene.buildings and scene.registration is None


def test_register_writes_an_opk_that_load_scene_reads(city, scene_copy, fake_fit, capsys):
    fake_fit.refuse = {"OBL_E01"}
    out = scene_copy / "refined.txt"
    assert main(["register", str(scene_copy), "-o", str(out)]) == 3                  # a refused photo: exit 3
    cap = capsys.readouterr()
    assert "fxtex: warning: registration: photo OBL_E01 keeps its published orientation" in cap.err
    rows = [ln for ln in cap.out.splitlines() if ln.startswith("OBL_")]
    assert len(rows) == 4 and any("no (would move more than the cap)" in r for r in rows)
    assert out.read_text().splitlines()[:2] == (city / "exterior.txt").read_text().splitlines()[:2]
    (scene_copy / "scene.toml").write_text((scene_copy / "scene.toml").read_text().replace("exterior.txt", "refined.txt"))
    refined = load_scene(scene_copy)
    truth = load_truth(city)
    published = {r.photo_id: r for r in read_opk(city / "exterior.txt")}
    for p in refined.photos:
        want = published[p.id].exterior if p.id == "OBL_E01" else truth.true_exteriors[p.id]
        assert np.abs(p.exterior.position - want.position).max() <= 1e-9
        assert np.abs(p.exterior.rotation - want.rotation).max() <= 1e-14
    # never over an input, never over a file without --overwrite
    assert main(["register", str(scene_copy), "-o", str(scene_copy / "refined.txt")]) == 2
    assert "is an input of the scene" in capsys.readouterr().err
    (scene_copy / "other.txt").write_text("mine\n")
    assert main(["register", str(scene_copy), "-o", str(scene_copy / "other.txt")]) == 2
    assert (scene_copy / "other.txt").read_text() == "mine\n"


# --------------------------------------------------------------------------- fxtex bake


def test_bake_exterior_no_register_and_the_report(city, tmp_path, fake_fit):
    fitted, from_file, off = tmp_path / "fitted", tmp_path / "file", tmp_path / "off"
    assert main(["bake", str(city), "-o", str(fitted)]) == 0
    assert fake_fit.calls == 1
    rep = report(fitted)
    assert rep["registration"]["enabled"] is True and rep["registration"]["source"] == "fit"
    assert rep["registration"]["photos_refused"] == [] and rep["registration"]["seconds"] == pytest.approx(0.01)
    photo = rep["photos"][0]["registration"]
    assert set(photo) == {"kept", "reason", "d_position_m", "d_angles_deg", "residual_before_px", "residual_after_px",
                          "iterations"} and photo["kept"] is True
    # the refined file, as `fxtex register` writes it: the same pages without a fit
    truth = load_truth(city)
    true_file = tmp_path / "true.txt"
    write_opk(true_file, {k: ExteriorOrientation(v.position, v.rotation) for k, v in truth.true_exteriors.items()},
              template=city / "exterior.txt")
    assert main(["bake", str(city), "-o", str(from_file), "--exterior", str(true_file)]) == 0
    assert fake_fit.calls == 1                                                       # --exterior: no fit
    rep = report(from_file)
    assert rep["registration"]["enabled"] is False and rep["registration"]["source"] == "file:true.txt"
    assert rep["settings"]["register"] is False and rep["photos"][0]["registration"] is None
    assert model_bytes(from_file) == model_bytes(fitted)
    # --no-register: the published (perturbed) orientations, recorded
    assert main(["bake", str(city), "-o", str(off), "--no-register"]) == 0
    rep = report(off)
    assert rep["registration"] == {"enabled": False, "source": "off", "exterior": None, "seconds": 0.0,
                                   "photos_refused": []}
    assert rep["settings"]["register"] is False
    assert model_bytes(off) != model_bytes(fitted)
    # a bad --exterior file: one line, exit 2
    bad = tmp_path / "bad.txt"
    bad.write_text("OBL_N01\t1\t2\t3\t0\t0\t0\n")
    assert main(["bake", str(city), "-o", str(tmp_path / "x"), "--exterior", str(bad)]) == 2


def test_bake_names_refused_photos_without_a_warning(city, tmp_path, fake_fit, capsys):
    """A photo whose refinement the fit refused (or did not try) is named and recorded, and baked
    from its published orientation as without registration: not a warning, exit 0."""
    fake_fit.refuse, fake_fit.untried = {"OBL_E01"}, {"OBL_N01"}
    out = tmp_path / "out"
    assert main(["bake", str(city), "-o", str(out), "--no-balance", "--no-consensus"]) == 0
    err = capsys.readouterr().err
    assert "warning" not in err
    assert "fxtex: registration: photo OBL_E01 keeps its published orientation (would move more than the cap)" in err
    assert "fxtex: registration: photo OBL_N01 keeps its published orientation (too few model edges)" in err
    rep = report(out)
    assert rep["registration"]["photos_refused"] == ["OBL_E01", "OBL_N01"]
    rec = {p["id"]: p["registration"] for p in rep["photos"]}
    assert rec["OBL_E01"]["kept"] is False and rec["OBL_E01"]["residual_after_px"] is None
    assert rec["OBL_N01"]["iterations"] == 0 and rec["OBL_S01"]["kept"] is True
    assert main(["merge", str(out)]) == 0


# --------------------------------------------------------------------------- render farm


def test_farm_registration_is_reused_and_redone_when_an_orientation_changes(scene_copy, tmp_path, fake_fit):
    out = tmp_path / "out"
    assert main(["bake", str(scene_copy), "-o", str(out), "--chunks", "2"]) == 0
    doc = json.loads((out / "registration.json").read_text())
    assert fake_fit.calls == 1 and doc["enabled"] and len(doc["photos"]) == 4
    first = model_bytes(out)
    # resumed: nothing changed, no fit
    assert main(["bake", str(scene_copy), "-o", str(out)]) == 0
    assert fake_fit.calls == 1
    # `fxtex merge` and the chunks agree on the stored orientations (no fit, up to date)
    assert main(["merge", str(out)]) == 0 and fake_fit.calls == 1
    # one published orientation changed: fitted again (the fake's result, hence the pages, stay the same)
    ext = scene_copy / "exterior.txt"
    recs = read_opk(ext)
    moved = {r.photo_id: r.exterior for r in recs}
    moved[recs[0].photo_id] = ExteriorOrientation(recs[0].position + [0.01, 0, 0], recs[0].rotation)
    write_opk(ext, moved, template=ext)
    assert main(["bake", str(scene_copy), "-o", str(out)]) == 0
    assert fake_fit.calls == 2
    assert json.loads((out / "registration.json").read_text())["hash"] != doc["hash"]
    assert model_bytes(out) == first


def test_chunked_bakes_with_registration_are_identical(city, tmp_path, fake_fit):
    single, two, tasks = tmp_path / "single", tmp_path / "two", tmp_path / "tasks"
    assert main(["bake", str(city), "-o", str(single), "--chunks", "1"]) == 0
    assert main(["bake", str(city), "-o", str(two), "--chunks", "2"]) == 0
    calls = fake_fit.calls
    assert main(["bake", str(city), "-o", str(tasks), "--chunk", "1/2", "--stats-wait", "0"]) == 0
    assert main(["bake", str(city), "-o", str(tasks), "--chunk", "2/2"]) == 0
    assert fake_fit.calls == calls + 1                                               # the second task reused it
    assert main(["merge", str(tasks)]) == 0
    assert model_bytes(single) == model_bytes(two) == model_bytes(tasks)
    hashes = [report(d)["chunks"]["hashes"] for d in (two, tasks)]
    assert hashes[0] == hashes[1]
    # the chunks follow the refined orientations: the published ones give other hashes
    plan = farm.plan_bake(city, BakeSettings(), 2)
    assert plan.hashes != [h for h in hashes[0]]


def test_a_chunk_task_waits_for_the_fit_another_holds_then_fits_itself(city, tmp_path, fake_fit):
    """A live holder of the register claim (here: this process's parent) that does not finish
    within the wait: the task fits itself (deterministic: the same orientations)."""
    work = tmp_path / "work"
    (work / farm_manifest.LOCKS_DIR).mkdir(parents=True)
    lock = work / farm_manifest.LOCKS_DIR / f"{farm_registration.REGISTER_CLAIM}.lock"
    lock.write_text(json.dumps({"host": farm_manifest.outdir.HOST, "pid": os.getppid(), "time": "now"}) + "\n")
    said = []
    scene = load_scene(city)
    got = farm_registration.prepare_scene(scene, BakeSettings(), work, say=said.append, wait_s=0.3, poll_s=0.05)
    assert fake_fit.calls == 1 and any("waiting for it" in s for s in said) and any("fitting here too" in s for s in said)
    assert json.loads(lock.read_text())["pid"] == os.getppid()                      # the other's claim left alone
    again = farm_registration.prepare_scene(scene, BakeSettings(), work, say=said.append)
    assert fake_fit.calls == 1                                                       # stored: reused at once
    assert all(np.array_equal(a.exterior.rotation, b.exterior.rotation) for a, b in zip(got.photos, again.photos))
    # --exterior file: applied, recorded; its orientations are what the stored scene of a merge gets
    true_file = tmp_path / "true.txt"
    write_opk(true_file, {p.id: p.exterior for p in got.photos}, template=city / "exterior.txt")
    off = BakeSettings(register=False)
    with_file = farm_registration.prepare_scene(scene, off, work, exterior=true_file)
    stored = farm_registration.stored_scene(scene, off, work)
    assert with_file.registration["source"] == stored.registration["source"] == "file:true.txt"
    assert all(np.abs(a.exterior.position - b.exterior.position).max() < 1e-9
               for a, b in zip(stored.photos, got.photos))
    assert apply_exterior_file(scene, true_file).registration["enabled"] is False


def test_real_fit_runs_through_the_farm(city, tmp_path):
    """The real fit (or reg-core's placeholder): a single run and a 2-chunk run give the same pages,
    and report.json records every photo."""
    a, b = tmp_path / "a", tmp_path / "b"
    ra = main(["bake", str(city), "-o", str(a), "--chunks", "1", "--no-balance"])
    rb = main(["bake", str(city), "-o", str(b), "--chunks", "2", "--no-balance"])
    assert ra == rb and ra in (0, 3)
    assert model_bytes(a) == model_bytes(b)
    rep = report(a)
    assert rep["registration"]["enabled"] is True and all(p["registration"] is not None for p in rep["photos"])


def test_dask_workers_bake_the_stored_registration(city, tmp_path, fake_fit):
    """Dask workers never fit: they plan on OUT/registration.json (farm.registration.stored_scene),
    so their chunk hashes are the driver's (else "the inputs changed") and the pages a single run's."""
    pytest.importorskip("distributed")
    single, dask_out = tmp_path / "single", tmp_path / "dask"
    assert main(["bake", str(city), "-o", str(single), "--chunks", "1", "--no-balance"]) == 0
    assert main(["bake", str(city), "-o", str(dask_out), "--workers", "2", "--no-balance"]) == 0
    assert fake_fit.calls == 2                          # once per OUT, in the driver
    assert model_bytes(single) == model_bytes(dask_out)
    assert report(dask_out)["registration"]["source"] == "fit"


def test_chunk_tasks_and_merge_with_an_exterior_file(city, tmp_path, fake_fit):
    """--chunk K/N tasks with --exterior FILE, then `fxtex merge OUT` (which knows the file from
    OUT/registration.json): the pages of one run with the same file."""
    truth = load_truth(city)
    true_file = tmp_path / "true.txt"
    write_opk(true_file, {k: ExteriorOrientation(v.position, v.rotation) for k, v in truth.true_exteriors.items()},
              template=city / "exterior.txt")
    single, tasks = tmp_path / "single", tmp_path / "tasks"
    assert main(["bake", str(city), "-o", str(single), "--exterior", str(true_file), "--no-balance"]) == 0
    for k in (1, 2):
        assert main(["bake", str(city), "-o", str(tasks), "--chunk", f"{k}/2", "--exterior", str(true_file),
                     "--no-balance"]) == 0
    assert main(["merge", str(tasks)]) == 0
    assert fake_fit.calls == 0 and model_bytes(single) == model_bytes(tasks)
    assert report(tasks)["registration"]["source"] == "file:true.txt"
