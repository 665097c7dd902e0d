"""shadelab: the flat / Gouraud / Phong software rasterizer, from Python.

The scene is the scene file format (docs/scene-format.md): ``render`` takes a
dict with exactly its keys, or the path of a scene file, and each keyword
override replaces one top-level key. Results are numpy views. See docs/python.md.
"""
import json
import os
from collections.abc import Mapping

from . import _core
from ._core import (Frame, Mesh, ShadelabWarning, diff, gen, heatmap, load_obj, load_plugin, models, read_image,
                    write_image)

__all__ = ["Frame", "Mesh", "ShadelabWarning", "diff", "gen", "heatmap", "load_obj", "load_plugin", "models", "read_image",
           "render", "render_exact", "write_image"]


def _plain(value):
    """json.dumps fallback: numpy arrays and scalars become lists and numbers."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"a scene value must be JSON data (dict, list, str, number, bool), "
                    f"got {type(value).__name__}")


def _source(scene, overrides):
    """(path, text, label) for _core: a scene file read by the CLI's reader, or
    scene-file text made from a dict (over the file's keys, with overrides)."""
    path = None
    if scene is None:
        data, label = {}, "scene"
    elif isinstance(scene, Mapping):
        data, label = dict(scene), "scene"
    elif isinstance(scene, (str, os.PathLike)):
        path = os.fspath(scene)
        if not overrides:
            return path, None, path
        _core._check_scene_file(path)  # the file's own errors, with the CLI's messages and lines
        with open(path, encoding="utf-8-sig") as f:
            data = json.load(f)
        label = f"{path} (with overrides)"
    else:
        raise TypeError(f"scene must be a dict, a path or None, got {type(scene).__name__}")
    for key, value in overrides.items():
        if value is None:
            data.pop(key, None)  # None removes the key: its default applies
        else:
            data[key] = value
    try:
        text = json.dumps(data, allow_nan=False, default=_plain)
    except ValueError as e:  # NaN or infinity
        raise ValueError(f"{label}: {e} (the scene format has no NaN or infinity)") from None
    return path, text, label


def render(scene=None, mesh=None, *, threads=0, outputs=(), **overrides):
    """Renders a scene as ``shadelab render --scene`` does, bit for bit.

    scene: a dict with the keys of docs/scene-format.md, the path of a scene
    file, or None (the built-in scene). mesh: a Mesh rendered in place of the
    scene's model, framed and lit the same way. Each keyword override is a
    top-level key of the format and replaces it (``shading={"mode": "gouraud"}``,
    ``image={"width": 640, "height": 480}``); None removes a key. threads: as
    ``--threads`` (0 = all cores; the image does not depend on it).
    outputs: per-pixel outputs besides color, depth and coverage, any of
    "primitive" (Frame.primitive, H x W uint32: the front-most triangle's
    index in the mesh, 0xffffffff = background) and "normal" (Frame.normal,
    H x W x 3 float32: the world-space normal the mode used); the colors are
    the same bits with or without them.
    Relative model paths are relative to the scene file, or to the working
    directory for a dict. Raises ValueError (bad scene, with the CLI's message
    and "did you mean"), OSError (a file that cannot be opened).
    """
    if mesh is not None and not isinstance(mesh, Mesh):
        raise TypeError(f"mesh must be a shadelab.Mesh, got {type(mesh).__name__}")
    path, text, label = _source(scene, overrides)
    if isinstance(outputs, str):
        outputs = (outputs,)
    return _core._render(path, text, label, mesh, threads, [str(o) for o in outputs])


def render_exact(scene=None, shape="sphere:0,0,0,1", *, threads=0, **overrides):
    """The exact (ray-cast) image of an analytic shape, as ``render --shape``.

    shape: the CLI's text, "sphere:CX,CY,CZ,R", "plane:CX,CY,CZ,SIZE" or
    "torus:CX,CY,CZ,R,r". The scene must not name a model. The camera, planes
    and lights frame the shape wherever the scene says nothing. The frame's
    stats are None (the rasterizer does not run). threads as for render (the
    ray caster's thread count, 0 = all cores).
    """
    path, text, label = _source(scene, overrides)
    return _core._render_exact(path, text, label, shape, threads)
