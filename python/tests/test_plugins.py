"""shadelab.load_plugin: the example's Minnaert plugin (built by the test suite) registers a model with a parameter,
which renders like `shadelab --plugin ... render`; refused files raise the documented exceptions."""
import os

import numpy as np
import pytest

import shadelab

PLUGIN_DIR = os.environ.get("SHADELAB_TEST_PLUGIN_DIR", "")
MINNAERT = os.path.join(PLUGIN_DIR, "libshadelab-model-minnaert.so")


def need(path):
    if not os.path.exists(path):
        pytest.skip(f"{path} not built (the C++ test suite builds the test plugins)")


def test_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        shadelab.load_plugin(str(tmp_path / "nothing.so"))


def test_a_shared_object_that_is_no_plugin_is_refused():
    path = os.path.join(PLUGIN_DIR, "libshadelab_test_not_a_plugin.so")
    need(path)
    with pytest.raises(ValueError, match="not a shadelab plugin"):
        shadelab.load_plugin(path)


def test_another_version_is_refused():
    path = os.path.join(PLUGIN_DIR, "libshadelab_test_other_version.so")
    need(path)
    with pytest.raises(ValueError, match="built against shadelab"):
        shadelab.load_plugin(path)


def test_minnaert_loads_lists_its_parameter_and_renders():
    need(MINNAERT)
    assert "minnaert" not in [m["name"] for m in shadelab.models()]
    shadelab.load_plugin(MINNAERT)
    model = {m["name"]: m for m in shadelab.models()}["minnaert"]
    assert [p["name"] for p in model["params"]] == ["k"]
    scene = {"image": {"width": 48, "height": 36}, "shading": {"lighting": "minnaert"},
             "material": {"params": {"k": 1.8}}}
    a = shadelab.render(scene)
    b = shadelab.render(scene, shading={"lighting": "blinn-phong"}, material=None)
    assert a.color.shape == (36, 48, 3)
    assert np.isfinite(a.color).all()
    assert not np.array_equal(a.color, b.color), "Minnaert darkening should change the image"
    with pytest.raises(ValueError, match="already loaded"):
        shadelab.load_plugin(MINNAERT)
    with pytest.raises(ValueError, match="out of range"):
        shadelab.render(scene, material={"params": {"k": 9.0}})
