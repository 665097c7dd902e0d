"""Meshes both ways: from numpy (validated) and from OBJ files, and the
generators of `shadelab gen`."""
import numpy as np
import pytest

import shadelab
from conftest import run

SMALL = {"width": 40, "height": 30}


def same_mesh(a, b):
    for name in ("positions", "normals", "indices", "material_ids"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and np.array_equal(x, y), name


def test_mesh_views_have_the_documented_shapes(cli, tmp_path):
    m = shadelab.gen.sphere(segments=8, rings=4)
    assert m.positions.shape == (m.vertex_count, 3) and m.positions.dtype == np.float32
    assert m.normals.shape == (m.vertex_count, 3) and m.normals.dtype == np.float32
    assert m.indices.shape == (m.triangle_count, 3) and m.indices.dtype == np.uint32
    assert m.material_ids.shape == (m.vertex_count,)
    assert m.triangle_count == 2 * 8 * (4 - 1)
    assert not m.positions.flags.writeable and np.shares_memory(m.positions, m.positions)


def test_mesh_from_numpy_equals_the_mesh_from_obj(cli, tmp_path):
    obj = tmp_path / "ico.obj"
    run(cli, "gen", "icosphere", "--level", 2, "-o", obj)
    loaded = shadelab.load_obj(str(obj))
    rebuilt = shadelab.Mesh(np.array(loaded.positions, dtype=np.float64), loaded.indices.astype(np.int64),
                            normals=loaded.normals.copy())
    same_mesh(loaded, rebuilt)
    a = shadelab.render(mesh=loaded, image=SMALL, shading={"mode": "gouraud"})
    b = shadelab.render(mesh=rebuilt, image=SMALL, shading={"mode": "gouraud"})
    assert a.color.tobytes() == b.color.tobytes() and a.depth.tobytes() == b.depth.tobytes()


@pytest.mark.parametrize("shape,kwargs,flags", [
    ("sphere", {"segments": 12, "rings": 6, "radius": 1.5}, ["--segments", 12, "--rings", 6, "--radius", 1.5]),
    ("icosphere", {"level": 1}, ["--level", 1]),
    ("torus", {"major": 1, "minor": 0.4, "major_segments": 10, "minor_segments": 6},
     ["--major", 1, "--minor", 0.4, "--major-segments", 10, "--minor-segments", 6]),
    ("cube", {"size": 1.5, "subdiv": 2}, ["--size", 1.5, "--subdiv", 2]),
    ("plane", {"subdiv": 3, "diagonal": "backward"}, ["--subdiv", 3, "--diagonal", "backward"]),
])
def test_gen_renders_like_cli_gen(cli, tmp_path, shape, kwargs, flags):
    obj = tmp_path / f"{shape}.obj"
    run(cli, "gen", shape, *flags, "--center", "0.5,0,0", "-o", obj)
    generated = getattr(shadelab.gen, shape)(center=(0.5, 0, 0), **kwargs)
    loaded = shadelab.load_obj(str(obj))
    assert generated.triangle_count == loaded.triangle_count
    # the same corners, triangle by triangle (the loader renumbers vertices in
    # order of use); gen writes the shortest text that reads back to the same float
    assert np.array_equal(generated.positions[generated.indices], loaded.positions[loaded.indices])
    assert np.array_equal(generated.normals[generated.indices], loaded.normals[loaded.indices])
    a = shadelab.render(mesh=generated, image=SMALL, camera={"eye": [1, 2, 3]})
    b = shadelab.render(mesh=loaded, image=SMALL, camera={"eye": [1, 2, 3]})
    assert a.color.tobytes() == b.color.tobytes() and a.depth.tobytes() == b.depth.tobytes()


def test_missing_normals_are_area_weighted_smooth_normals():
    m = shadelab.gen.icosphere(level=1)
    bare = shadelab.Mesh(m.positions, m.indices)
    # independent oracle: sum of un-normalized face normals (area weights) per vertex, normalized
    p = m.positions.astype(np.float64)
    t = m.indices.astype(np.int64)
    face = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    acc = np.zeros_like(p)
    for k in range(3):
        np.add.at(acc, t[:, k], face)
    expected = acc / np.linalg.norm(acc, axis=1, keepdims=True)
    assert np.abs(bare.normals - expected).max() < 1e-6


def test_write_obj_round_trips(tmp_path):
    m = shadelab.gen.torus(major_segments=8, minor_segments=4)
    m.write_obj(str(tmp_path / "t.obj"))
    back = shadelab.load_obj(str(tmp_path / "t.obj"))
    assert np.array_equal(m.positions[m.indices], back.positions[back.indices])


def test_materials_and_ids():
    m = shadelab.gen.plane(subdiv=1)
    ids = np.array([0, 1, 0, 1])
    mesh = shadelab.Mesh(m.positions, m.indices, m.normals, material_ids=ids,
                         materials=[{"name": "red", "kd": [1, 0, 0]}, {"name": "green", "kd": [0, 1, 0], "ks": 0}])
    assert [d["name"] for d in mesh.materials] == ["red", "green"]
    assert mesh.material_ids.tolist() == [0, 1, 0, 1]
    frame = shadelab.render(mesh=mesh, image=SMALL, camera={"eye": [0, 3, 0.01]})
    assert frame.coverage.any()


BAD_MESHES = [
    ("positions must have shape (N, 3)", dict(positions=np.zeros((3, 2)), indices=[[0, 1, 2]])),
    ("positions must be a float array", dict(positions=np.zeros((3, 3), dtype=complex), indices=[[0, 1, 2]])),
    ("is not finite", dict(positions=[[0, 0, 0], [1, 0, 0], [0, np.nan, 0]], indices=[[0, 1, 2]])),
    ("is not finite", dict(positions=[[0, 0, 0], [1, 0, 0], [0, 1e39, 0]], indices=[[0, 1, 2]])),
    ("beyond +-1e15", dict(positions=[[0, 0, 0], [1, 0, 0], [0, 1e16, 0]], indices=[[0, 1, 2]])),
    ("indices must have shape (N, 3)", dict(positions=np.eye(3), indices=[0, 1, 2])),
    ("indices must be an integer array", dict(positions=np.eye(3), indices=[[0.0, 1.0, 2.0]])),
    ("indices[0, 2] = 3 is out of range", dict(positions=np.eye(3), indices=[[0, 1, 3]])),
    ("indices[0, 0] = -1 is out of range", dict(positions=np.eye(3), indices=[[-1, 1, 2]])),
    ("normals must have shape (3, 3)", dict(positions=np.eye(3), indices=[[0, 1, 2]], normals=np.eye(2, 3))),
    ("must be unit length", dict(positions=np.eye(3), indices=[[0, 1, 2]], normals=2 * np.eye(3))),
    ("is not finite", dict(positions=np.eye(3), indices=[[0, 1, 2]], normals=np.full((3, 3), np.inf))),
    ("material_ids[1] = 1 is out of range", dict(positions=np.eye(3), indices=[[0, 1, 2]], material_ids=[0, 1, 0])),
    ("material_ids must have shape (3,)", dict(positions=np.eye(3), indices=[[0, 1, 2]], material_ids=[0, 0])),
    ("unknown material key 'kdd'", dict(positions=np.eye(3), indices=[[0, 1, 2]], materials=[{"kdd": 1}])),
]


@pytest.mark.parametrize("message,kwargs", BAD_MESHES, ids=[m for m, _ in BAD_MESHES])
def test_invalid_meshes_raise_value_error(message, kwargs):
    with pytest.raises(ValueError, match=None) as e:
        shadelab.Mesh(**kwargs)
    assert message in str(e.value)


def test_uvs_are_none_without_texture_coordinates_and_n_by_2_float32_with_them():
    assert shadelab.gen.torus(major_segments=6, minor_segments=4).uvs is None
    m = shadelab.gen.torus(major_segments=6, minor_segments=4, uvs=True)
    assert m.uvs.shape == (m.vertex_count, 2) and m.uvs.dtype == np.float32
    assert m.vertex_count == 7 * 5  # the seams' vertices doubled
    assert not m.uvs.flags.writeable
    assert m.uvs.min() == 0.0 and m.uvs.max() == 1.0
    p = shadelab.gen.plane(subdiv=2, uvs=True)
    # u along +x, v along -z: the corner at (x, z) = (-1, -1) is (u, v) = (0, 1)
    corner = np.flatnonzero((p.positions[:, 0] == -1) & (p.positions[:, 2] == -1))[0]
    assert tuple(p.uvs[corner]) == (0.0, 1.0)


def test_uvs_round_trip_through_obj_files(cli, tmp_path):
    m = shadelab.gen.plane(subdiv=3, uvs=True)
    path = tmp_path / "plane_uv.obj"
    m.write_obj(str(path))
    loaded = shadelab.load_obj(str(path))
    # corner by corner: the loader renumbers vertices in order of use
    for name in ("positions", "normals", "uvs"):
        assert np.array_equal(getattr(m, name)[m.indices], getattr(loaded, name)[loaded.indices]), name
    # the CLI's gen writes the same texture coordinates, and its checker MTL and PNG
    obj = tmp_path / "torus_checker.obj"
    run(cli, "gen", "torus", "--major-segments", 8, "--minor-segments", 4, "--checker", 4, "-o", obj)
    assert (tmp_path / "torus_checker.mtl").exists() and (tmp_path / "torus_checker_checker.png").exists()
    from_cli = shadelab.load_obj(str(obj))
    generated = shadelab.gen.torus(major_segments=8, minor_segments=4, uvs=True)
    assert np.array_equal(generated.uvs[generated.indices], from_cli.uvs[from_cli.indices])
    no_tex = shadelab.load_obj(str(obj), textures=False)
    assert np.array_equal(no_tex.uvs, from_cli.uvs)


def test_uvs_from_numpy_are_validated_and_assignable():
    m = shadelab.gen.plane(subdiv=1)
    n = m.vertex_count
    good = np.linspace(0, 1, 2 * n).reshape(n, 2)
    mesh = shadelab.Mesh(m.positions, m.indices, uvs=good)
    assert mesh.uvs.dtype == np.float32 and np.array_equal(mesh.uvs, good.astype(np.float32))
    with pytest.raises(ValueError, match=r"uvs must have shape \(4, 2\), got \(4, 3\)"):
        shadelab.Mesh(m.positions, m.indices, uvs=np.zeros((n, 3)))
    with pytest.raises(ValueError, match=r"uvs must have shape \(4, 2\), got \(3, 2\)"):
        shadelab.Mesh(m.positions, m.indices, uvs=np.zeros((n - 1, 2)))
    bad = good.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"uvs\[2\] = .* is not finite"):
        shadelab.Mesh(m.positions, m.indices, uvs=bad)
    with pytest.raises(ValueError, match="uvs must be a float array"):
        shadelab.Mesh(m.positions, m.indices, uvs=np.array([["a", "b"]] * n))
    bad[2, 1] = 1e20
    with pytest.raises(ValueError, match=r"beyond \+-1e15"):
        mesh.uvs = bad
    assert np.array_equal(mesh.uvs, good.astype(np.float32))  # a refused assignment changes nothing
    mesh.uvs = good[::-1].copy()
    assert np.array_equal(mesh.uvs, good[::-1].astype(np.float32))
    mesh.uvs = None
    assert mesh.uvs is None
