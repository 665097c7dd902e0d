"""Two Python threads rendering at once give the images they give serially
(the GIL is released while rendering, and each render has its own Renderer)."""
import threading

import shadelab

SCENES = [
    {"image": {"width": 96, "height": 64}, "shading": {"mode": "phong"}},
    {"image": {"width": 80, "height": 60}, "shading": {"mode": "gouraud"}, "camera": {"eye": [1, 2, 3]}},
]


def test_two_threads_equal_serial():
    mesh = shadelab.gen.torus(major_segments=48, minor_segments=24)
    serial = [shadelab.render(s, mesh=mesh, threads=t).color.tobytes() for s, t in zip(SCENES, (2, 1))]
    results = [[], []]
    errors = []

    def work(i):
        try:
            for _ in range(15):
                results[i].append(shadelab.render(SCENES[i], mesh=mesh, threads=2 - i).color.tobytes())
        except Exception as e:  # reported below, not lost in the thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for i in range(2):
        assert len(results[i]) == 15
        assert all(r == serial[i] for r in results[i])


def test_exact_renders_in_threads_equal_serial():
    scene = {"image": {"width": 64, "height": 48}}
    serial = shadelab.render_exact(scene, shape="torus:0,0,0,1,0.3").color.tobytes()
    out = []
    threads = [threading.Thread(target=lambda: out.append(
        shadelab.render_exact(scene, shape="torus:0,0,0,1,0.3").color.tobytes())) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == [serial, serial]


def test_render_releases_the_gil():
    """With a switch interval of 1,000 s, the main thread gets the GIL back
    while the other thread renders only if render() releases it; otherwise
    the other thread keeps it until it has finished."""
    import sys
    started, state = threading.Event(), {"done": False}

    def work():
        started.set()
        shadelab.render(image={"width": 200, "height": 150}, threads=1)
        state["done"] = True

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000)
    try:
        t = threading.Thread(target=work)
        t.start()
        started.wait()
        seen_done = state["done"]
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert state["done"]
    assert not seen_done, "the main thread only ran again after the render: the GIL was held"
