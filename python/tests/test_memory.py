"""Rendering 1,000 small frames (and taking their numpy views) does not grow
the process: frames, meshes and views are freed with their last reference."""
import gc
import os

import shadelab

PAGE = os.sysconf("SC_PAGE_SIZE")


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE


def test_thousand_frames_do_not_grow_rss():
    mesh = shadelab.gen.sphere(segments=16, rings=8)
    scene = {"image": {"width": 64, "height": 48}}

    def one():
        frame = shadelab.render(scene, mesh=mesh, threads=1)
        views = (frame.color, frame.depth, frame.coverage, frame.stats)
        return float(views[0].sum())

    for _ in range(100):  # warm-up: allocator pools, OpenMP threads, numpy caches
        one()
    gc.collect()
    before = rss_bytes()
    for _ in range(1000):
        one()
    gc.collect()
    grown = rss_bytes() - before
    # One leaked 64x48 frame is 52 KiB (color, depth, coverage); 1,000 of them
    # would be ~51 MiB. Allow 8 MiB for allocator noise.
    assert grown < 8 * 2**20, f"RSS grew by {grown / 2**20:.1f} MiB over 1,000 frames"


def test_thousand_meshes_do_not_grow_rss():
    import numpy as np
    positions = np.random.default_rng(1).random((3000, 3))
    indices = np.arange(3000).reshape(1000, 3)
    for _ in range(50):
        shadelab.Mesh(positions, indices).positions.sum()
    gc.collect()
    before = rss_bytes()
    for _ in range(1000):
        shadelab.Mesh(positions, indices).positions.sum()  # 72 KiB of arrays each
    gc.collect()
    grown = rss_bytes() - before
    assert grown < 8 * 2**20, f"RSS grew by {grown / 2**20:.1f} MiB over 1,000 meshes"
