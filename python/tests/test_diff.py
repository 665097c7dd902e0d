"""shadelab.diff and heatmap are `shadelab diff`: the same metrics, gates and
heatmap, on Frames, arrays or files; models() lists the registry."""
import json
import math

import numpy as np
import pytest

import shadelab
from conftest import read_pfm, run

SMALL = {"width": 40, "height": 30}


@pytest.fixture(scope="module")
def pair(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("diff")
    mesh = shadelab.gen.sphere(segments=16, rings=8)
    a = shadelab.render(mesh=mesh, image=SMALL, shading={"mode": "gouraud"}, camera={"eye": [0, 0, 3]})
    b = shadelab.render_exact(image=SMALL, camera={"eye": [0, 0, 3]})
    a.to_png(str(d / "a.png"), alpha=True)
    b.to_png(str(d / "b.png"), alpha=True)
    return a, b, d


def cli_json(cli, *args):
    proc = run(cli, "diff", *args, "--json", check=False)
    assert proc.returncode in (0, 1), proc.stderr
    return {k: (float(v) if v in ("inf", "-inf") else v) for k, v in json.loads(proc.stdout).items()}


def test_diff_of_files_equals_cli(cli, pair):
    a, b, d = pair
    expected = cli_json(cli, d / "a.png", d / "b.png")
    assert shadelab.diff(str(d / "a.png"), str(d / "b.png")) == expected
    assert expected["compared_pixels"] > 0 and expected["rmse"] > 0


def test_gates_equal_cli(cli, pair):
    a, b, d = pair
    for gates, flags in (({"fail": 0.5}, ["--fail", 0.5]), ({"fail": 1e-4}, ["--fail", 1e-4]),
                         ({"fail_percent": 50}, ["--fail-percent", 50]), ({"fail_percent": 0}, ["--fail-percent", 0]),
                         ({"max_mismatch": 0}, ["--max-mismatch", 0]), ({"max_mismatch": 10**6}, ["--max-mismatch", 10**6])):
        expected = cli_json(cli, d / "a.png", d / "b.png", *flags)
        assert shadelab.diff(str(d / "a.png"), str(d / "b.png"), **gates)["pass"] == expected["pass"], gates
    assert not shadelab.diff(str(d / "a.png"), str(d / "b.png"), fail=1e-4)["pass"]


def test_frames_and_arrays_equal_pfm_files(cli, pair, tmp_path):
    a, b, d = pair
    a.to_pfm(str(tmp_path / "a.pfm"))
    b.to_pfm(str(tmp_path / "b.pfm"))
    a.coverage_to_png(str(tmp_path / "ca.png"))
    b.coverage_to_png(str(tmp_path / "cb.png"))
    expected = cli_json(cli, tmp_path / "a.pfm", tmp_path / "b.pfm", "--mask-a", tmp_path / "ca.png",
                        "--mask-b", tmp_path / "cb.png")
    assert shadelab.diff(a, b) == expected  # a Frame brings its coverage
    assert shadelab.diff(a.color, b.color, mask_a=a.coverage, mask_b=b.coverage) == expected
    assert shadelab.diff(str(tmp_path / "a.pfm"), b, mask_a=str(tmp_path / "ca.png")) == expected


def test_identical_images_have_infinite_psnr():
    f = shadelab.render(image=SMALL)
    r = shadelab.diff(f, f)
    assert r["rmse"] == 0 and math.isinf(r["psnr_db"]) and r["pass"] is None  # no gate, no verdict
    assert shadelab.diff(f, f, fail=0)["pass"] is True
    u8 = np.rint(f.color * 255).astype(np.uint8)
    assert shadelab.diff(u8, u8)["compared_pixels"] == SMALL["width"] * SMALL["height"]


def test_heatmap_equals_cli(cli, pair, tmp_path):
    a, b, d = pair
    run(cli, "diff", d / "a.png", d / "b.png", "--heatmap", tmp_path / "h.pfm", "--side-by-side", tmp_path / "s.pfm",
        check=False)
    assert np.array_equal(shadelab.heatmap(str(d / "a.png"), str(d / "b.png")), read_pfm(tmp_path / "h.pfm"))
    assert np.array_equal(shadelab.heatmap(str(d / "a.png"), str(d / "b.png"), side_by_side=True),
                          read_pfm(tmp_path / "s.pfm"))


def test_read_and_write_image_round_trip(tmp_path):
    f = shadelab.render(image=SMALL)
    shadelab.write_image(str(tmp_path / "x.pfm"), f.color)
    assert np.array_equal(shadelab.read_image(str(tmp_path / "x.pfm")), f.color)


def test_models_lists_the_cli_models(cli):
    names = [m["name"] for m in shadelab.models()]
    help_text = run(cli, "render", "--help").stdout + run(cli, "render", "--help").stderr
    assert names and len(set(names)) == len(names)
    for m in shadelab.models():
        assert isinstance(m["summary"], str) and m["summary"]
        assert isinstance(m["params"], list)
        for p in m["params"]:
            assert set(p) == {"name", "summary", "default", "min", "max", "min_open", "max_open"}
        # every listed model renders
        assert shadelab.render(image={"width": 8, "height": 6}, shading={"lighting": m["name"]}).coverage.any()
