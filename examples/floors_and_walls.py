#!/usr/bin/python3
"""Floors and walls of a real scan, side by side: a notebook-style walk through the
Python module (each block is one notebook cell).

    /usr/bin/python3 examples/floors_and_walls.py SCAN [OUT_FOLDER]

With matplotlib it shows (or, without a display, saves) one figure of the two renders;
without it, it saves floors.png and walls.png. Run from a build tree with
PYTHONPATH=build/python, or after installing Lucent.
"""
import pathlib
import sys
import time

import numpy as np

import lucent

scan = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "../shared/data/pcl_room_scan/room_scan1.pcd")
out = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "out")
out.mkdir(parents=True, exist_ok=True)

# %% Read the scan: columns are numpy arrays (x, y, z views of float32 offsets from a
# float64 origin; xyz a float64 copy).
cloud = lucent.read(scan)
print(f"{scan.name}: {cloud}, origin {cloud.origin}, crs {cloud.crs and cloud.crs['description']}")
xyz = cloud.xyz
print("extent (world units):", np.ptp(xyz, axis=0).round(3))

# %% Estimate normals (paper Step 1, as `lucent normals`) and keep them with the points.
start = time.perf_counter()
normals = lucent.normals(cloud)
print(f"normals in {time.perf_counter() - start:.2f} s; zero (no neighbourhood): {int((normals == 0).all(axis=1).sum())}")
rgb = None if cloud.rgba is None else cloud.rgba[:, :3]
cloud = lucent.PointCloud(xyz, rgb=rgb, normals=normals, origin=cloud.origin, **cloud.attributes)

# %% What the scan is made of: the dominant directions (floors, wall families) and planes.
planes = lucent.planes(cloud)
print("up:", np.round(planes["up"], 3), "-", planes["up_reason"])
for k, d in enumerate(planes["directions"]):
    print(f"  dir:{k} {d['kind']:<10} normal {np.round(d['normal'], 3)} {100 * d['fraction']:.0f}% of the surface, "
          f"{len(d['planes'])} planes")

# %% Frame the bulk of the scan (rays through doors and windows reach far beyond the
# room): look at the middle of the 2nd-98th percentile box from above one of its corners.
lo, hi = np.percentile(xyz, [2, 98], axis=0)
up = np.asarray(planes["up"])
centre = (lo + hi) / 2
extent = hi - lo
eye = centre + np.array([0.35, -0.9, 0.0]) * extent.max() + up * 1.1 * extent.max()

# %% Prepare once, render twice: a light along the floors' normal makes floors bright and
# walls dim; one along the walls' normals does the opposite. The second render reuses the
# preparation (normals, up, colours, density estimate).
prepared = lucent.prepare(cloud, width=640, height=480, opacity=0.3, eye=eye, look_at=centre)
images = {}
for light in ("floors", "walls"):
    start = time.perf_counter()
    images[light] = prepared.render(light=light)
    print(f"{light}: rendered in {time.perf_counter() - start:.2f} s  ({prepared.report['command']})")

# %% Show them side by side (matplotlib), else save PNGs.
try:
    import matplotlib
    if not matplotlib.get_backend() or "agg" in matplotlib.get_backend().lower():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is None:
    for light, image in images.items():
        lucent.save_png(out / f"{light}.png", image)
        print("wrote", out / f"{light}.png")
else:
    figure, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for axis, (light, image) in zip(axes, images.items()):
        axis.imshow(np.clip(image, 0, 1))
        axis.set_title(f"light={light!r}")
        axis.axis("off")
    figure.tight_layout()
    figure.savefig(out / "floors_and_walls.png", dpi=100)
    print("wrote", out / "floors_and_walls.png")
    if matplotlib.get_backend().lower() != "agg":
        plt.show()
