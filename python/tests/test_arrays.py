"""Frame arrays: shapes, dtypes, orientation (row 0 = top) and zero-copy views."""
import io

import numpy as np
import pytest

import shadelab
from conftest import run

W, H = 48, 32


@pytest.fixture(scope="module")
def frame():
    return shadelab.render(image={"width": W, "height": H})


def test_shapes_and_dtypes(frame):
    assert (frame.width, frame.height, frame.shape) == (W, H, (H, W))
    assert frame.color.shape == (H, W, 3) and frame.color.dtype == np.float32
    assert frame.depth.shape == (H, W) and frame.depth.dtype == np.float32
    assert frame.coverage.shape == (H, W) and frame.coverage.dtype == np.bool_
    assert frame.coverage.any() and not frame.coverage.all()
    # window depth: 1.0 exactly where nothing was drawn, < 1 where something was
    assert np.all(frame.depth[~frame.coverage] == 1.0)
    assert np.all(frame.depth[frame.coverage] < 1.0)
    assert np.all((frame.color >= 0) & (frame.color <= 1))


def test_arrays_are_read_only_views_of_the_frame(frame):
    a, b = frame.color, frame.color
    assert np.shares_memory(a, b)  # both look at the frame's own buffer: no copy
    assert a.base is not None and not a.flags.owndata
    for arr in (frame.color, frame.depth, frame.coverage):
        assert not arr.flags.writeable
        with pytest.raises(ValueError):
            arr[0, 0] = 0


def test_view_keeps_the_frame_alive():
    color = shadelab.render(image={"width": W, "height": H}).color
    expected = shadelab.render(image={"width": W, "height": H}).color.copy()
    import gc
    gc.collect()
    assert np.array_equal(color, expected)


def test_row_zero_is_the_top_of_the_image():
    # one triangle above the camera's axis, at world +Y: it must cover only the upper rows
    positions = np.array([[-1, 0.2, 0], [1, 0.2, 0], [0, 1, 0]], dtype=np.float32)
    mesh = shadelab.Mesh(positions, np.array([[0, 1, 2]]))
    f = shadelab.render(mesh=mesh, image={"width": W, "height": H},
                        camera={"eye": [0, 0, 3], "target": [0, 0, 0]})
    rows = np.nonzero(f.coverage.any(axis=1))[0]
    assert rows.size > 0 and rows.max() < H // 2, rows


def test_color_matches_the_png_orientation(tmp_path, cli):
    from PIL import Image  # python3-pil, a dependency of python3-matplotlib
    scene = {"image": {"width": W, "height": H}, "camera": {"eye": [0, 2.5, 2.5]}}
    f = shadelab.render(scene)
    run(cli, "render", "--size", f"{W}x{H}", "--eye", "0,2.5,2.5", "-o", tmp_path / "cli.png")
    png = np.asarray(Image.open(tmp_path / "cli.png").convert("RGB"))
    expected = np.rint(np.clip(f.color, 0, 1) * 255).astype(np.uint8)
    assert np.array_equal(png, expected)
    assert not np.array_equal(png, png[::-1])  # the test would not notice a flip otherwise


def test_repr_png_is_the_png_file(tmp_path, frame):
    data = frame._repr_png_()
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    frame.to_png(str(tmp_path / "f.png"))
    assert (tmp_path / "f.png").read_bytes() == data


def test_alpha_png_carries_the_coverage(tmp_path, frame):
    from PIL import Image
    frame.to_png(str(tmp_path / "rgba.png"), alpha=True)
    rgba = np.asarray(Image.open(tmp_path / "rgba.png"))
    assert rgba.shape == (H, W, 4)
    assert np.array_equal(rgba[..., 3] == 255, frame.coverage)


def test_repr_names_size_and_mode(frame):
    assert "48x32 phong" in repr(frame)
