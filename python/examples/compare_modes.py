"""The lecture's comparison: flat, Gouraud and Phong side by side on a coarse
sphere, and each mode's error against the exact (ray-cast) sphere as the
tessellation gets finer.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/compare_modes.py [out.png]
"""
import sys

import matplotlib
matplotlib.use("Agg")  # writes a file; works without a display
import matplotlib.pyplot as plt

import shadelab

out = sys.argv[1] if len(sys.argv) > 1 else "compare_modes.png"
# One camera and one light for the meshes and the exact sphere, so only the interpolation differs.
scene = {"image": {"width": 240, "height": 180},
         "camera": {"eye": [0, 0, 3.2], "target": [0, 0, 0], "near": 0.5, "far": 10},
         "lights": [{"type": "point", "position": [3, 4, 5]}], "material": {"ks": 0.6, "shininess": 40}}
exact = shadelab.render_exact(scene, shape="sphere:0,0,0,1")
modes = ["flat", "gouraud", "phong"]

fig, ax = plt.subplots(1, 5, figsize=(17, 3.4))
coarse = shadelab.gen.sphere(segments=16, rings=8)
for a, mode in zip(ax, modes):
    a.imshow(shadelab.render(scene, mesh=coarse, shading={"mode": mode}).color)
    a.set_title(f"{mode}, {coarse.triangle_count} triangles"), a.axis("off")
ax[3].imshow(exact.color), ax[3].set_title("exact"), ax[3].axis("off")

for mode in modes:
    spheres = [shadelab.gen.sphere(segments=n, rings=n // 2) for n in (8, 16, 32, 64, 128)]
    errors = [shadelab.diff(shadelab.render(scene, mesh=m, shading={"mode": mode}), exact)["rmse"] for m in spheres]
    ax[4].loglog([m.triangle_count for m in spheres], errors, "o-", label=mode)
ax[4].set_xlabel("triangles"), ax[4].set_ylabel("RMSE against the exact sphere"), ax[4].legend()
fig.tight_layout()
fig.savefig(out, dpi=80)
print(f"wrote {out}")
