"""Input that used to crash FCL, overflow or allocate tens of GiB: refused with the field named,
or (large polygons) handled by kept libraries."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rs_ompl.planning import check_sampling, plan
from rs_ompl.world import World
from rs_ompl.world.scene import SceneError, load_scene, load_tpcap, scene_from_dict

ROOT = Path(__file__).resolve().parent.parent
BASE = {
    "bounds": {"xmin": -5, "xmax": 25, "ymin": -6, "ymax": 8},
    "vehicle": {"wheelbase": 2.8, "front_overhang": 0.96, "rear_overhang": 0.929,
                "width": 1.942, "turning_radius": 3.0},
    "start": [0.0, 2.0, 0.0], "goal": [12.0, -2.0, 0.0], "obstacles": [],
}


def scene(**changes) -> dict:
    return {**json.loads(json.dumps(BASE)), **changes}


@pytest.mark.parametrize(("obstacle", "field"), [
    ({"polygon": [[0, -4], [1e154, -4], [8, -1.2]]}, "obstacles[0].polygon"),
    ({"polygon": [[0, -4], [2e6, -4], [8, -1.2]]}, "obstacles[0].polygon"),
    ({"box": {"center": [1e200, 0], "size": [1, 1]}}, "obstacles[0].box.center[0]"),
    ({"box": {"center": [17, -2], "size": [1e200, 1]}}, "obstacles[0].box.size[0]"),
    ({"box": {"center": [17, -2], "size": [3e6, 1]}}, "obstacles[0].box"),
    ({"box": {"center": [17, -2], "size": [1, 1], "colour": "red"}}, "unknown field"),
])
def test_huge_or_unknown_obstacle_fields_are_refused(obstacle, field):
    with pytest.raises(SceneError, match=field.replace("[", r"\[").replace("]", r"\]")):
        scene_from_dict(scene(obstacles=[obstacle]))


def test_huge_mesh_vertex_is_refused(tmp_path):
    (tmp_path / "m.obj").write_text("v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "s.json").write_text(json.dumps(scene(obstacles=[{"mesh": "m.obj"}])))
    with pytest.raises(SceneError, match=r"obstacles\[0\]\.mesh"):
        load_scene(tmp_path / "s.json")


def test_integer_beyond_float_range(tmp_path):
    text = json.dumps(scene()).replace('"xmax": 25', '"xmax": 1' + "0" * 400)
    (tmp_path / "s.json").write_text(text)
    with pytest.raises(SceneError, match=r"scene\.bounds\.xmax: must be finite"):
        load_scene(tmp_path / "s.json")


def test_far_bounds_are_refused():
    with pytest.raises(SceneError, match="scene.bounds"):
        scene_from_dict(scene(bounds={"xmin": -5, "xmax": 5e6, "ymin": -6, "ymax": 8}))


def test_tpcap_fractional_vertex_count(tmp_path):
    case = tmp_path / "Case.csv"
    case.write_text("0,0,0,10,0,0\n1\n4.5\n1,1,2,1,2,2,1,2\n")
    with pytest.raises(SceneError, match="vertex count must be an integer"):
        load_tpcap(case)
    case.write_text("0,0,0,10,0,0\n1\n4\n1,1,2,1,2,2,1,2\n")
    assert len(load_tpcap(case).obstacles) == 1


def test_polygon_of_100k_vertices():
    n = 100_000
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 2.0 + 0.3 * np.sin(37 * t)
    pts = np.column_stack([20 + r * np.cos(t), 4 + r * np.sin(t)])
    world = World(scene_from_dict(scene(obstacles=[{"polygon": pts.tolist()}])))
    assert world.collides((17.5, 4.0, 0.0))  # rear axle inside the star's hull
    assert not world.collides((0.0, 2.0, 0.0))


def test_self_touching_polygon_names_the_place():
    bowtie = [[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]]  # a vertex on another edge
    with pytest.raises(SceneError, match=r"obstacles\[0\]\.polygon: .*ntersection"):
        scene_from_dict(scene(obstacles=[{"polygon": bowtie}]))


def test_tiny_resolution_or_radius_is_refused_before_allocating():
    ok = scene_from_dict(scene())
    check_sampling(ok, 0.1)
    with pytest.raises(ValueError, match="resolution 1e-09 m"):
        check_sampling(ok, 1e-9)
    steer = scene(vehicle={**BASE["vehicle"], "turning_radius": 1e-9})
    with pytest.raises(ValueError, match="turning radius 1e-09 m"):
        plan(scene_from_dict(steer), "prmstar", 1.0)


def test_plan_with_tiny_resolution_under_a_memory_cap():
    """With the guard gone this would allocate ~35 GiB; under a 2 GiB cap it would die."""
    script = ("import resource\nresource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))\n"
              "from rs_ompl.cli import main\nraise SystemExit(main(['plan', 'parallel-parking',"
              " '--resolution', '1e-9', '--time', '1']))")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert "rs-ompl: error: resolution 1e-09 m" in proc.stderr


@pytest.mark.parametrize("clockwise", [False, True])
def test_triangles_are_counter_clockwise_and_cover_the_polygon(clockwise):
    from rs_ompl.world.polygon import signed_area, triangulate

    pts = np.array([[0, 0], [4, 0], [4, 4], [2, 1], [1, 1], [0, 4]], float)  # concave, collinear
    tri = triangulate(pts[::-1] if clockwise else pts)
    areas = np.array([signed_area(t) for t in tri])
    assert (areas > 0).all()  # the prism faces of collision.py assume this
    assert abs(areas.sum() - abs(signed_area(pts))) < 1e-12
