"""Per-pixel outputs: render(..., outputs=...) gives Frame.primitive and
Frame.normal, the same values `shadelab render --write-primitive/--write-normal`
writes, and leaves the colors bit for bit as they are without them."""
import numpy as np
import pytest

import shadelab
from conftest import read_pfm, run

SMALL = {"width": 40, "height": 30}
MODES = ["mask", "flat", "gouraud", "phong"]


@pytest.mark.parametrize("mode", MODES)
def test_outputs_match_the_cli_and_leave_colors_unchanged(cli, tmp_path, mode):
    plain = shadelab.render(image=SMALL, shading={"mode": mode})
    assert plain.primitive is None and plain.normal is None
    frame = shadelab.render(image=SMALL, shading={"mode": mode}, outputs=("primitive", "normal"))
    assert np.array_equal(frame.color, plain.color)
    prim, nrm = frame.primitive, frame.normal
    assert prim.dtype == np.uint32 and prim.shape == (30, 40)
    assert nrm.dtype == np.float32 and nrm.shape == (30, 40, 3)
    # background where nothing was drawn, a triangle index elsewhere
    assert np.all((prim == 0xFFFFFFFF) == ~frame.coverage)
    assert np.all(nrm[~frame.coverage] == 0)
    if mode == "mask":
        assert np.all(nrm == 0)
    else:
        lengths = np.linalg.norm(nrm[frame.coverage], axis=1)
        assert np.allclose(lengths, 1.0, atol=1e-5)
    npy, pfm = tmp_path / "prim.npy", tmp_path / "normal.pfm"
    run(cli, "render", "--size", "40x30", "--mode", mode, "-o", tmp_path / "c.png", "--write-primitive", npy,
        "--write-normal", pfm)
    assert np.array_equal(np.load(npy), prim)
    assert np.array_equal(read_pfm(pfm), nrm)


def test_unknown_output_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown per-pixel output 'depht'"):
        shadelab.render(image=SMALL, outputs=("depht",))
