"""Scene files and TPCAP cases: loading, validation errors naming the field, far-away frames."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from rs_ompl.planning import check_problem
from rs_ompl.world import World, load_scene, load_tpcap
from rs_ompl.world.scene import SceneError, scene_from_dict

ROOT = Path(__file__).resolve().parent.parent
TPCAP = ROOT.parent / "shared" / "tpcap"
BASE = {
    "name": "t", "bounds": {"xmin": -5, "xmax": 25, "ymin": -6, "ymax": 8},
    "vehicle": {"wheelbase": 2.8, "front_overhang": 0.96, "rear_overhang": 0.929,
                "width": 1.942, "turning_radius": 3.0},
    "start": [0.0, 2.0, 0.0], "goal": [12.0, -2.0, 0.0],
    "obstacles": [{"polygon": [[0, -4], [8, -4], [8, -1.2], [0, -1.2]]},
                  {"box": {"center": [17, -2.6], "size": [4.6, 1.9], "yaw": 0.0}}],
}


def test_bundled_scenes_load_and_are_posed_validly():
    files = sorted((ROOT / "scenes").glob("*.json"))
    assert len(files) >= 6
    for f in files:
        scene = load_scene(f)
        assert scene.description
        check_problem(scene, World(scene))


def test_issue_example_schema():
    scene = scene_from_dict(BASE)
    assert len(scene.obstacles) == 2 and scene.vehicle.turning_radius == 3.0


def _broken(path, value):
    data = json.loads(json.dumps(BASE))
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


@pytest.mark.parametrize(("path", "value", "field"), [
    (["bounds"], KeyError, "scene.bounds"),
    (["bounds", "xmax"], -10, "scene.bounds"),
    (["vehicle", "width"], "wide", "scene.vehicle.width"),
    (["vehicle", "turning_radius"], -1, "scene.vehicle.turning_radius"),
    (["vehicle", "max_steer"], 0.5, "scene.vehicle"),
    (["start"], [0, 1], "scene.start"),
    (["goal", 2], float("nan"), "scene.goal"),
    (["obstacles", 0, "polygon"], [[0, 0], [4, 4], [4, 0], [0, 4]], "scene.obstacles[0].polygon"),
    (["obstacles", 1, "box", "size"], [4.6, 0], "scene.obstacles[1].box.size"),
    (["obstacles", 1], {"circle": 3}, "scene.obstacles[1]"),
    (["obstacles", 1], {"mesh": "missing.stl"}, "scene.obstacles[1].mesh"),
    (["colour"], "red", "unknown field"),
])
def test_malformed_scene_names_the_field(path, value, field):
    with pytest.raises(SceneError, match=field.replace("[", r"\[").replace("]", r"\]")):
        scene_from_dict(_broken(path, value))


def test_bad_json_file(tmp_path):
    f = tmp_path / "bad.json"
    f.write_text("{not json")
    with pytest.raises(SceneError, match="not valid JSON"):
        load_scene(f)


@pytest.mark.skipif(not TPCAP.is_dir(), reason="shared/tpcap not present")
def test_tpcap_cases_load():
    for i in range(1, 13):
        path = TPCAP / f"Case{i}.csv"
        v = [float(t) for t in path.read_text().strip().split(",")]
        scene = load_tpcap(path)
        assert len(scene.obstacles) == int(v[6])
        assert scene.vehicle.turning_radius == pytest.approx(2.8 / math.tan(0.75))
        assert -math.pi < scene.start[2] <= math.pi and -math.pi < scene.goal[2] <= math.pi
        assert math.isclose(math.remainder(scene.goal[2] - v[5], 2 * math.pi), 0, abs_tol=1e-12)
        check_problem(scene, World(scene))


@pytest.mark.skipif(not TPCAP.is_dir(), reason="shared/tpcap not present")
def test_tpcap_far_from_origin_keeps_precision(tmp_path):
    v = [float(t) for t in (TPCAP / "Case3.csv").read_text().strip().split(",")]
    n = int(v[6])
    shifted = list(v)
    for k in (0, 3):
        shifted[k] += 1e9
        shifted[k + 1] -= 2e9
    pos = 7 + n
    for i in range(pos, len(v), 2):
        shifted[i] += 1e9
        shifted[i + 1] -= 2e9
    far = tmp_path / "far.csv"
    far.write_text(",".join(repr(x) for x in shifted))
    near, away = load_tpcap(TPCAP / "Case3.csv"), load_tpcap(far)
    assert away.origin == (v[0] + 1e9, v[1] - 2e9)
    assert np.allclose(near.goal, away.goal, atol=1e-6)
    for a, b in zip(near.obstacles, away.obstacles, strict=True):
        assert np.allclose(a.vertices, b.vertices, atol=1e-6)
    back = away.to_file_frame([away.goal])[0]
    assert back[0] == pytest.approx(v[3] + 1e9, abs=1e-6)
    assert back[1] == pytest.approx(v[4] - 2e9, abs=1e-6)


def test_bad_tpcap(tmp_path):
    f = tmp_path / "x.csv"
    f.write_text("1,2,3,4,5,6,1,4,0,0,1,1")
    with pytest.raises(SceneError, match="expected"):
        load_tpcap(f)
