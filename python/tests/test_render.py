"""Python renders are the CLI's renders, bit for bit (PFM), for every mode and
illumination model, for meshes given in memory and for the exact shapes."""
import json

import numpy as np
import pytest

import shadelab
from conftest import read_pfm, run, write_json

SMALL = {"width": 40, "height": 30}
MODES = ["mask", "flat", "gouraud", "phong"]


def cli_render(cli, tmp_path, args, tag="cli"):
    color, depth, cov = (tmp_path / f"{tag}.pfm", tmp_path / f"{tag}_depth.pfm", tmp_path / f"{tag}_cov.png")
    run(cli, "render", *args, "-o", color, "--depth", depth, "--coverage", cov)
    return color, depth, cov


def py_files(frame, tmp_path, tag="py"):
    color, depth, cov = (tmp_path / f"{tag}.pfm", tmp_path / f"{tag}_depth.pfm", tmp_path / f"{tag}_cov.png")
    frame.to_pfm(str(color))
    frame.depth_to_pfm(str(depth))
    frame.coverage_to_png(str(cov))
    return color, depth, cov


def assert_same_files(a, b):
    for x, y in zip(a, b):
        assert x.read_bytes() == y.read_bytes(), f"{x} and {y} differ"


@pytest.mark.parametrize("lighting", [m["name"] for m in shadelab.models()])
@pytest.mark.parametrize("mode", MODES)
def test_scene_file_render_is_bit_identical_to_cli(cli, tmp_path, mode, lighting):
    scene = {"image": SMALL, "shading": {"mode": mode, "lighting": lighting},
             "lights": [{"type": "point", "position": [2, 3, 3], "color": 1},
                        {"type": "directional", "direction": [-1, 0.2, 0.5], "color": [0.2, 0.3, 0.4]}]}
    path = write_json(tmp_path / "scene.json", scene)
    frame = shadelab.render(str(path))
    assert_same_files(cli_render(cli, tmp_path, ["--scene", path]), py_files(frame, tmp_path))
    # the PFM holds exactly the frame's array (row 0 = top)
    assert np.array_equal(read_pfm(tmp_path / "py.pfm"), frame.color)
    assert np.array_equal(read_pfm(tmp_path / "py_depth.pfm"), frame.depth)


def test_dict_and_overrides_equal_the_file(cli, tmp_path):
    base = {"image": SMALL, "shading": {"mode": "phong"}, "material": {"kd": [0.8, 0.3, 0.2]}}
    path = write_json(tmp_path / "scene.json", base)
    flat = {**base, "shading": {"mode": "flat"}}
    write_json(tmp_path / "flat.json", flat)
    cli_files = cli_render(cli, tmp_path, ["--scene", tmp_path / "flat.json"])
    for frame in (shadelab.render(flat),
                  shadelab.render(base, shading={"mode": "flat"}),
                  shadelab.render(str(path), shading={"mode": "flat"}),
                  shadelab.render(path, shading={"mode": "flat"})):  # PathLike
        assert_same_files(cli_files, py_files(frame, tmp_path))
    # an override replaces the whole key: image without background -> black again
    with_bg = shadelab.render({"image": {**SMALL, "background": [1, 0, 0]}})
    replaced = shadelab.render({"image": {**SMALL, "background": [1, 0, 0]}}, image=SMALL)
    assert with_bg.color[0, 0].tolist() == [1, 0, 0]
    assert replaced.color[0, 0].tolist() == [0, 0, 0]
    # None removes a key: its default applies
    assert shadelab.render({"image": SMALL, "ambient": 0}, ambient=None).color.tobytes() == \
        shadelab.render({"image": SMALL}).color.tobytes()


def test_default_scene_equals_cli_default(cli, tmp_path):
    frame = shadelab.render(image=SMALL)
    assert_same_files(cli_render(cli, tmp_path, ["--size", "40x30"]), py_files(frame, tmp_path))


def test_numpy_values_in_a_scene_dict(cli, tmp_path):
    scene = {"image": {"width": np.int64(40), "height": 30},
             "camera": {"eye": np.array([0.0, 1.0, 4.0], dtype=np.float32)}}
    plain = {"image": SMALL, "camera": {"eye": [0.0, 1.0, 4.0]}}
    assert shadelab.render(scene).color.tobytes() == shadelab.render(plain).color.tobytes()


@pytest.mark.parametrize("mode", MODES)
def test_mesh_argument_renders_like_the_obj(cli, tmp_path, mode):
    obj = tmp_path / "torus.obj"
    run(cli, "gen", "torus", "--major-segments", 24, "--minor-segments", 12, "-o", obj)
    cli_files = cli_render(cli, tmp_path, [obj, "--size", "40x30", "--mode", mode])
    loaded = shadelab.load_obj(str(obj))
    frame = shadelab.render(mesh=loaded, image=SMALL, shading={"mode": mode})
    assert_same_files(cli_files, py_files(frame, tmp_path))
    # the mesh replaces the scene's model
    assert_same_files(cli_files, py_files(
        shadelab.render({"model": "does-not-matter.obj"}, mesh=loaded, image=SMALL, shading={"mode": mode}), tmp_path))


@pytest.mark.parametrize("shape", ["sphere:0,0,0,1", "torus:0,0,0,1,0.3", "plane:0,0,0,2"])
def test_render_exact_is_bit_identical_to_cli_shape(cli, tmp_path, shape):
    cli_files = cli_render(cli, tmp_path, ["--shape", shape, "--size", "40x30", "--eye", "0,1,3"])
    frame = shadelab.render_exact(shape=shape, image=SMALL, camera={"eye": [0, 1, 3]})
    assert_same_files(cli_files, py_files(frame, tmp_path))
    assert frame.stats is None


def test_stats_have_the_keys_of_render_frames(cli, tmp_path):
    proc = run(cli, "render", "--size", "40x30", "--mode", "gouraud", "--frames", 1, "-o", tmp_path / "x.png")
    expected = json.loads(proc.stdout.strip().splitlines()[-1])
    stats = shadelab.render(image=SMALL, shading={"mode": "gouraud"}, threads=2).stats
    assert set(stats) == set(expected)
    for key in ("mode", "lighting", "triangles", "width", "height", "frames", "pixels_shaded", "fragments"):
        assert stats[key] == expected[key], key
    assert stats["threads"] == 2
    assert stats["ms_median"] >= 0


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_thread_count_does_not_change_the_image(threads):
    ref = shadelab.render(image=SMALL, threads=1)
    assert shadelab.render(image=SMALL, threads=threads).color.tobytes() == ref.color.tobytes()
