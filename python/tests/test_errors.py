"""Every error path raises the documented exception with the CLI's message:
ValueError for a bad scene, mesh or argument, OSError for files that cannot be
opened or written, TypeError for arguments of the wrong Python type."""
import os

import numpy as np
import pytest

import shadelab
from conftest import cli_error, run, write_json

SMALL = {"width": 16, "height": 12}


def test_unknown_top_level_key_suggests(tmp_path, cli):
    with pytest.raises(ValueError, match=r"unknown key 'shadng' at the top level; did you mean 'shading'\?"):
        shadelab.render(shadng={"mode": "flat"})
    with pytest.raises(ValueError, match=r"^scene: unknown key 'colr' in lights\[0\]; did you mean 'color'\?$"):
        shadelab.render({"lights": [{"type": "point", "position": [0, 0, 1], "colr": 1}]})


def test_dict_messages_are_the_cli_messages_without_the_line(tmp_path, cli):
    bad = {"camera": {"fov": 200}}
    path = write_json(tmp_path / "bad.json", bad)
    proc = run(cli, "render", "--scene", path, "-o", tmp_path / "x.png", check=False)
    assert proc.returncode == 3
    cli_message = cli_error(proc)  # "<path>:1: camera.fov must be in (0, 180) degrees, got 200"
    with pytest.raises(ValueError) as e:
        shadelab.render(bad)
    assert str(e.value) == "scene: " + cli_message.split(": ", 1)[1]
    with pytest.raises(ValueError) as e:
        shadelab.render(str(path))
    assert str(e.value) == cli_message
    with pytest.raises(ValueError) as e:  # the file is fine, the override is not
        shadelab.render(write_json(tmp_path / "ok.json", {}), camera={"fov": 200})
    assert str(e.value).startswith(str(tmp_path / "ok.json") + " (with overrides): camera.fov must be in (0, 180)")


def test_usage_errors_found_later_are_value_errors(tmp_path, cli):
    with pytest.raises(ValueError, match=r"the image size 20000x10 is out of range"):
        shadelab.render(image={"width": 20000, "height": 10})
    with pytest.raises(ValueError, match="the camera far distance must be greater than near"):
        shadelab.render(camera={"near": 500})
    with pytest.raises(ValueError, match="did you mean 'blinn-phong'"):
        shadelab.render(shading={"lighting": "blinn-phon"})


@pytest.mark.parametrize("threads", [-1, 1025])
def test_threads_out_of_range(threads):
    with pytest.raises(ValueError, match=r"threads must be in \[0, 1024\]"):
        shadelab.render(image=SMALL, threads=threads)


def test_missing_files_are_os_errors(tmp_path, cli):
    missing = tmp_path / "missing.json"
    proc = run(cli, "render", "--scene", missing, "-o", tmp_path / "x.png", check=False)
    with pytest.raises(FileNotFoundError) as e:
        shadelab.render(str(missing))
    assert str(e.value) == cli_error(proc)
    with pytest.raises(FileNotFoundError):
        shadelab.render(str(missing), image=SMALL)
    with pytest.raises(IsADirectoryError):
        shadelab.render(str(tmp_path))
    with pytest.raises(FileNotFoundError, match="nope.obj"):
        shadelab.render({"model": str(tmp_path / "nope.obj")})
    with pytest.raises(FileNotFoundError):
        shadelab.load_obj(str(tmp_path / "nope.obj"))
    with pytest.raises(FileNotFoundError):
        shadelab.diff(str(tmp_path / "a.png"), str(tmp_path / "b.png"))


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads any file")
def test_unreadable_file_is_permission_error(tmp_path):
    p = write_json(tmp_path / "s.json", {})
    p.chmod(0)
    with pytest.raises(PermissionError):
        shadelab.render(str(p))


def test_malformed_files_are_value_errors(tmp_path):
    (tmp_path / "bad.obj").write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(ValueError, match=r"bad.obj:3:"):
        shadelab.load_obj(str(tmp_path / "bad.obj"))
    (tmp_path / "bad.json").write_text("{\n  \"image\": {\"width\": 10,}\n}\n")
    with pytest.raises(ValueError, match=r"bad.json:2: invalid JSON"):
        shadelab.render(str(tmp_path / "bad.json"))
    (tmp_path / "x.png").write_bytes(b"not a png")
    with pytest.raises(ValueError, match="not a readable PNG"):
        shadelab.diff(str(tmp_path / "x.png"), str(tmp_path / "x.png"))


def test_output_errors_are_os_errors(tmp_path):
    f = shadelab.render(image=SMALL)
    with pytest.raises(OSError, match="does-not-exist"):
        f.to_png(str(tmp_path / "does-not-exist" / "x.png"))
    with pytest.raises(OSError, match="is a directory"):
        (tmp_path / "d.png").mkdir() or f.to_png(str(tmp_path / "d.png"))
    with pytest.raises(ValueError, match="to_pfm writes PFM; the file name must end in .pfm"):
        f.to_pfm(str(tmp_path / "x.png"))
    with pytest.raises(OSError, match="unsupported image type"):
        shadelab.write_image(str(tmp_path / "x.bmp"), f.color)


def test_nan_and_non_json_values():
    with pytest.raises(ValueError, match="no NaN or infinity"):
        shadelab.render(ambient=float("nan"))
    with pytest.raises(TypeError, match="JSON data"):
        shadelab.render(ambient=object())
    with pytest.raises(TypeError, match="scene must be a dict"):
        shadelab.render(42)
    with pytest.raises(TypeError, match="mesh must be a shadelab.Mesh"):
        shadelab.render(mesh=np.zeros((3, 3)))


def test_render_exact_errors():
    with pytest.raises(ValueError, match="unknown shape|shape"):
        shadelab.render_exact(shape="cube:0,0,0,1")
    with pytest.raises(ValueError, match="must not name a model"):
        shadelab.render_exact({"model": "x.obj"})


def test_generator_and_diff_argument_errors():
    with pytest.raises(ValueError):
        shadelab.gen.sphere(segments=2)
    with pytest.raises(ValueError, match="diagonal must be 'forward' or 'backward'"):
        shadelab.gen.plane(diagonal="sideways")
    a = np.zeros((4, 4, 3), np.float32)
    with pytest.raises(ValueError, match="images differ in size"):
        shadelab.diff(a, np.zeros((4, 5, 3), np.float32))
    with pytest.raises(ValueError, match="threshold must be a finite number >= 0"):
        shadelab.diff(a, a, threshold=-1)
    with pytest.raises(ValueError, match=r"fail_percent must be in \[0, 100\]"):
        shadelab.diff(a, a, fail_percent=101)
    with pytest.raises(ValueError, match="max_mismatch must be a whole number >= 0"):
        shadelab.diff(a, a, max_mismatch=-1)
    with pytest.raises(ValueError, match="scale must be a finite number > 0"):
        shadelab.heatmap(a, a, scale=0)
    with pytest.raises(ValueError, match="mask_a is 2x2 but the image is 4x4"):
        shadelab.diff(a, a, mask_a=np.ones((2, 2), bool))
    with pytest.raises(ValueError, match=r"must have shape \(H, W\), \(H, W, 3\) or \(H, W, 4\)"):
        shadelab.diff(np.zeros((4, 4, 2)), a)


def test_warnings_are_shadelab_warnings(tmp_path):
    (tmp_path / "m.obj").write_text("mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.warns(shadelab.ShadelabWarning, match="missing.mtl"):
        shadelab.load_obj(str(tmp_path / "m.obj"))
    with pytest.warns(shadelab.ShadelabWarning, match="missing.mtl"):
        shadelab.render({"model": str(tmp_path / "m.obj"), "image": SMALL})
