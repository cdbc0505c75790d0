"""The Python module against the real library: loading, candidates, score, transfer, spill,
rollout and render, errors, the GIL, the README's snippet and the example script. Runs with
/usr/bin/python3 -m pytest, PYTHONPATH at the built module (ctest sets both)."""
import contextlib
import io
import os
import re
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import sagat

SOURCE_DIR = os.environ.get(
    "SAGAT_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SCENARIOS = os.path.join(SOURCE_DIR, "scenarios")
HANDLE_GRASP = os.path.join(SCENARIOS, "grasps", "blue_mug_handle.yaml")
POUR_DEMO = os.path.join(SCENARIOS, "demos", "pour.csv")
QUICK_PARTICLES = 40  # as the CLI tests: a short pour

# Contact-GraspNet's hand frame in ours (README: x_E = -y_H, y_E = x_H, z_E = z_H, 0.1034 m).
X_HE = np.array([[0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.1034],
                 [0.0, 0.0, 0.0, 1.0]])


@pytest.fixture(scope="module")
def mug():
    return sagat.load_object("blue_mug")


@pytest.fixture(scope="module")
def pour():
    return sagat.load_task("pour")


@pytest.fixture(scope="module")
def sampled(mug, pour):
    return sagat.sample_candidates(mug, pour, count=30, seed=1)


def test_import_offers_the_api():
    for name in ("load_object", "load_task", "load_library", "Candidates", "read_candidates",
                 "sample_candidates", "score", "transfer", "spill", "rollout", "render"):
        assert hasattr(sagat, name), name
    assert issubclass(sagat.InputError, ValueError)
    assert os.path.isdir(sagat.scenarios_dir())


def test_loading_by_name_and_by_file_agree(mug, pour):
    by_file = sagat.load_object(os.path.join(SCENARIOS, "objects", "blue_mug.yaml"))
    assert mug.name == by_file.name == "blue_mug"
    assert os.path.samefile(mug.file, by_file.file)
    assert pour.name == "pour"
    assert sagat.load_task(os.path.join(SCENARIOS, "tasks", "shake.yaml")).name == "shake"
    library = sagat.load_library("blue_mug")
    same = sagat.load_library(os.path.join(SCENARIOS, "libraries", "blue_mug.json"))
    assert "pour" in library.tasks
    assert library.delta("pour") == same.delta("pour") > 0
    assert pour.X_WO.shape == (4, 4) and pour.camera["width"] == 320


def test_names_resolve_in_sagat_scenarios_dir(tmp_path, monkeypatch):
    (tmp_path / "objects").mkdir()
    with open(os.path.join(SCENARIOS, "objects", "glass.yaml"), encoding="utf-8") as f:
        glass = f.read()
    (tmp_path / "objects" / "my_glass.yaml").write_text(glass)
    monkeypatch.setenv("SAGAT_SCENARIOS_DIR", str(tmp_path))
    assert sagat.scenarios_dir() == str(tmp_path)
    assert sagat.load_object("my_glass").file == str(tmp_path / "objects" / "my_glass.yaml")
    with pytest.raises(sagat.InputError, match="blue_mug"):  # not in this catalogue
        sagat.load_object("blue_mug")
    assert sagat.load_task("pour").name == "pour"  # the built-in pour needs no file


def test_a_bad_file_is_an_input_error_naming_file_and_field(tmp_path):
    bad = tmp_path / "neg_mass.yaml"
    bad.write_text("name: m\nshape: {type: cup}\nmass: -0.2\n")
    with pytest.raises(sagat.InputError) as error:
        sagat.load_object(str(bad))
    assert "neg_mass.yaml" in str(error.value)
    assert "mass" in str(error.value)
    with pytest.raises(ValueError, match="no_such_task"):
        sagat.load_task("no_such_task")
    with pytest.raises(sagat.InputError, match="no_such_library.*libraries"):
        sagat.load_library("no_such_library")
    truncated = tmp_path / "truncated.json"
    truncated.write_text('{"format": "sagat.library/1", "tasks": {')
    with pytest.raises(sagat.InputError, match="truncated.json"):
        sagat.load_library(str(truncated))


def test_candidates_round_trip_through_arrays(sampled):
    poses = sampled.poses
    assert poses.shape == (30, 4, 4)
    again = sagat.Candidates.from_arrays(poses, sampled.widths, sampled.scores)
    np.testing.assert_allclose(again.poses, poses, atol=1e-12)
    np.testing.assert_array_equal(again.widths, sampled.widths)
    np.testing.assert_array_equal(again.scores, sampled.scores)
    assert again.ids == [f"det{i}" for i in range(30)]
    assert again[1].id == "det1" and again[-1].id == "det29"


def test_contact_graspnet_arrays_convert_as_the_file_reader(sampled, pour, tmp_path):
    # the sampled grasps as a Contact-GraspNet camera would report them
    X_OC = np.linalg.inv(pour.X_WO) @ pour.camera["X_WC"]
    X_CH = np.linalg.inv(X_OC) @ sampled.poses @ np.linalg.inv(X_HE)
    from_arrays = sagat.Candidates.from_arrays(
        X_CH, sampled.widths, sampled.scores, convention="contact_graspnet", detector_frame=X_OC)
    np.testing.assert_allclose(from_arrays.poses, sampled.poses, atol=1e-9)
    # the same numbers as a detector file, through `sagat candidates --from` 's reader
    text = tmp_path / "cgn.txt"
    np.savetxt(text, np.hstack([X_CH.reshape(-1, 16), sampled.scores[:, None],
                                sampled.widths[:, None]]), fmt="%.17g")
    from_file = sagat.read_candidates(str(text), format="contact_graspnet", detector_frame=X_OC)
    np.testing.assert_allclose(from_file.poses, from_arrays.poses, atol=1e-12)
    # a y-closing hand is another frame: the poses differ
    other = sagat.Candidates.from_arrays(X_CH, convention="contact_graspnet",
                                         detector_frame=X_OC, closing_axis="y")
    assert np.abs(other.poses - sampled.poses).max() > 0.1
    # without the tool offset the grasp centres sit at the hand's base, 0.1034 m back
    at_base = sagat.Candidates.from_arrays(X_CH, convention="contact_graspnet",
                                           detector_frame=X_OC, tool_offset=0.0)
    shift = np.linalg.norm(at_base.poses[:, :3, 3] - sampled.poses[:, :3, 3], axis=1)
    np.testing.assert_allclose(shift, 0.1034, atol=1e-9)


def test_gpd_arrays_convert_as_the_file_reader(sampled, tmp_path):
    # GPD's hand: the rotation's columns approach, binormal (closing), axis; x_E = -axis
    R_EH = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # columns of H in E
    hands = sampled.poses.copy()
    hands[:, :3, :3] = sampled.poses[:, :3, :3] @ R_EH
    from_arrays = sagat.Candidates.from_arrays(hands, sampled.widths, sampled.scores,
                                               convention="gpd")
    np.testing.assert_allclose(from_arrays.poses, sampled.poses, atol=1e-9)
    R = hands[:, :3, :3]
    rows = np.hstack([hands[:, :3, 3], R[:, :, 0], R[:, :, 1], R[:, :, 2],
                      sampled.widths[:, None], sampled.scores[:, None]])
    text = tmp_path / "gpd.txt"
    np.savetxt(text, rows, fmt="%.17g")
    np.testing.assert_allclose(sagat.read_candidates(str(text), format="gpd").poses,
                               from_arrays.poses, atol=1e-12)


def test_a_bad_pose_array_names_the_pose():
    poses = np.tile(np.eye(4), (3, 1, 1))
    poses[1, :3, :3] *= 2.0
    with pytest.raises(sagat.InputError, match=r"poses\[1\].*orthonormal"):
        sagat.Candidates.from_arrays(poses)
    with pytest.raises(sagat.InputError, match="candidates.*sagat.Candidates"):
        sagat.score("blue_mug", "pour", "blue_mug", poses)  # arrays go through from_arrays
    with pytest.raises(sagat.InputError, match="widths"):
        sagat.Candidates.from_arrays(np.tile(np.eye(4), (2, 1, 1)), widths=[0.0])
    for axis in ("z", "xy"):
        with pytest.raises(sagat.InputError, match="must be 'x' or 'y'"):
            sagat.Candidates.from_arrays(np.tile(np.eye(4), (1, 1, 1)),
                                         convention="contact_graspnet", closing_axis=axis)
    with pytest.raises(sagat.InputError, match="unknown candidate format"):
        sagat.Candidates.from_arrays(np.tile(np.eye(4), (1, 1, 1)), convention="graspnet")


def test_score_runs_in_a_thread_with_the_gil_released(mug, pour, sampled):
    two = sagat.Candidates.from_arrays(sampled.poses[:2], sampled.widths[:2], sampled.scores[:2])
    result = {}

    def run():
        result["score"] = sagat.score(mug, pour, "blue_mug", two, seed=1, threads=2,
                                      particles=QUICK_PARTICLES)

    worker = threading.Thread(target=run)
    ticks = 0
    worker.start()
    while worker.is_alive():  # the main thread runs Python while the rollouts run
        ticks += 1
        time.sleep(0.001)
    worker.join()
    assert ticks > 50, "the main thread did not run while score ran"
    score = result["score"]
    assert score["object"] == "blue_mug" and score["task"] == "pour"
    assert score["particles"] == QUICK_PARTICLES
    rows = score["evaluations"]
    assert [r["id"] for r in rows] == ["det0", "det1"]
    for row in rows:
        assert 0 <= row["confidence"] <= 1
        assert row["accepted"] == (row["confidence"] > score["delta"])
        assert row["status"] in ("ok", "object_dropped", "grasp_missed", "unreachable")
        assert isinstance(row["success"]["ok"], bool)
        assert row["liquid"]["particles"] == QUICK_PARTICLES
    # the first sampled grasp pours as the library's successes did (README quick start)
    assert rows[0]["status"] == "ok" and rows[0]["accepted"]
    confidences = {r["id"]: r["confidence"] for r in rows}
    assert sorted(confidences, key=lambda i: -confidences[i]) == score["ranking"]


def test_transfer_decides_as_algorithm_1(mug, pour, sampled):
    decision = sagat.transfer(mug, pour, "blue_mug", sampled, seed=1, threads=2,
                              search="one_shot_only", particles=QUICK_PARTICLES)
    assert decision["candidates"] == 30 and 0 < decision["in_region"] <= 30
    tried = decision["tried"]
    assert len(tried) == decision["algorithm1_rollouts"] == decision["rollouts"]
    # every candidate tried before the choice was rejected; the choice passes delta
    assert all(not t["passes_delta"] for t in tried[:-1])
    if decision["grasp"] is not None:
        assert decision["grasp"] == tried[-1] and tried[-1]["confidence"] > decision["delta"]
    with pytest.raises(sagat.InputError, match="search"):
        sagat.transfer(mug, pour, "blue_mug", sampled, search="greedy")


def test_spill_of_the_demonstrated_grasp_pours(mug):
    report = sagat.spill(mug, grasp=HANDLE_GRASP, particles=QUICK_PARTICLES)
    assert report["status"] == "ok"
    assert report["volume"]["particles"] == QUICK_PARTICLES
    assert report["success"] is True
    assert report["ml"]["poured"] > 0.5 * report["volume"]["fill_ml"]
    assert report["pour"]["start_s"] < report["pour"]["end_s"]
    # a "grasp" at the base's centre, inside the mug, pours nothing: one report per candidate
    reports = sagat.spill(mug, sagat.Candidates.from_arrays(np.eye(4)[None]),
                          particles=QUICK_PARTICLES)
    assert [r["label"] for r in reports] == ["det0"]
    assert reports[0]["success"] is False and reports[0]["status"] != "ok"


def test_rollout_record_and_render_arrays(mug, tmp_path):
    record_file = str(tmp_path / "record.json")
    record = sagat.rollout(mug, HANDLE_GRASP, trajectory=POUR_DEMO, particles=QUICK_PARTICLES,
                           camera=False, record_particles=True, out=record_file)
    assert record["format"] == "sagat.rollout/1"
    assert record["status"] == "ok"
    assert os.path.exists(record_file)

    image = sagat.render(record_file, time=4.5)  # the liquid lies in the target bowl
    camera = image["camera"]
    height, width = camera["height"], camera["width"]
    assert image["rgb"].shape == (height, width, 3) and image["rgb"].dtype == np.uint8
    assert image["depth"].shape == (height, width) and image["depth"].dtype == np.float32
    assert image["labels"].shape == (height, width) and image["labels"].dtype.kind in "iu"
    assert {"fx", "fy", "cx", "cy"} <= camera.keys()
    # the head camera is about a metre from the mug and the table
    drawn = image["depth"][np.isfinite(image["depth"])]
    assert drawn.size > 0.5 * height * width
    assert 0.3 < drawn.min() and drawn.max() < 3.0
    names = set(image["label_names"].values())
    assert {"table", "object", "liquid"} <= names
    assert image["action_region"]["visible"]
    assert abs(image["t"] - 4.5) < 0.05
    table = [label for label, name in image["label_names"].items() if name == "table"][0]
    assert (image["labels"] == table).sum() > 0.1 * height * width
    with pytest.raises(sagat.InputError, match="pour.yaml"):
        sagat.render(os.path.join(SCENARIOS, "tasks", "pour.yaml"))


def test_render_of_the_object_at_rest_sees_it_on_the_table(mug, pour):
    image = sagat.render(object=mug, task=pour)
    names = set(image["label_names"].values())
    assert {"object", "table", "target"} <= names
    assert not {"gripper", "liquid"} & names
    assert image["camera"]["fx"] == pour.camera["fx"]
    np.testing.assert_array_equal(image["camera"]["X_WC"], pour.camera["X_WC"])
    # the object's pixels lie at the depth of the object's origin seen from the camera
    X_CO = np.linalg.inv(pour.camera["X_WC"]) @ pour.X_WO
    object_label = [k for k, v in image["label_names"].items() if v in ("object", "action_region")]
    on_object = np.isin(image["labels"], object_label)
    assert on_object.sum() > 100
    assert abs(np.median(image["depth"][on_object]) - X_CO[2, 3]) < 0.08
    with pytest.raises(sagat.InputError, match="one of"):
        sagat.render(object=mug, scene="scene.yaml")


def readme_python_section():
    """The README's Python snippet and the output it shows."""
    with open(os.path.join(SOURCE_DIR, "README.md"), encoding="utf-8") as f:
        text = f.read()
    section = text[text.index("### Use it from Python"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    shown = re.search(r"```python\n.*?```\nIt prints:\n```\n(.*?)```", section, re.S).group(1)
    return code, shown


def test_the_readme_snippet_prints_what_the_readme_shows():
    code, shown = readme_python_section()
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(code, "README.md", "exec"), {})
    assert printed.getvalue() == shown


def test_the_example_script_ranks_contact_graspnet_arrays(tmp_path, sampled, pour):
    script = os.path.join(SOURCE_DIR, "examples", "score_contact_graspnet.py")
    # an .npz as Contact-GraspNet's arrays would come
    X_OC = np.linalg.inv(pour.X_WO) @ pour.camera["X_WC"]
    npz = tmp_path / "predictions.npz"
    np.savez(npz, pred_grasps_cam=np.linalg.inv(X_OC) @ sampled.poses[:2] @ np.linalg.inv(X_HE),
             scores=sampled.scores[:2], gripper_openings=sampled.widths[:2])
    run = subprocess.run([sys.executable, script, str(npz), "--particles", str(QUICK_PARTICLES),
                          "--threads", "2", "--plot", str(tmp_path / "ranking.png")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines[0].startswith("2 grasps of blue_mug for pour")
    ranked = [line.split()[1] for line in lines[2:4]]
    assert sorted(ranked) == ["det0", "det1"]
