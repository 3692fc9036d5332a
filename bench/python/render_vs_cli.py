#!/usr/bin/python3
"""Python vs CLI render time on one file, same options, same image (checked).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/render_vs_cli.py LUCENT_BIN FILE [RUNS] [SIZE]

Prints the median of RUNS (default 5) wall times of:
  cli        `lucent render FILE -o x.pfm` (process start, read, prepare, render, write)
  python     lucent.render(lucent.read(FILE)) in one process (read, prepare, render)
  prepared   a Prepared's render with another light (the preparation reused)
Threads: all cores unless OMP_NUM_THREADS is set.
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np

import lucent

binary, path = sys.argv[1], sys.argv[2]
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5
size = sys.argv[4] if len(sys.argv) > 4 else "1024x1024"
width, height = (int(v) for v in size.split("x"))
warnings.simplefilter("ignore", lucent.LucentWarning)


def timed(fn):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "x.pfm")
    cli_s, _ = timed(lambda: subprocess.run([binary, "render", path, "-o", out, "-q", "--size", size], check=True))
    with open(out, "rb") as f:
        f.readline(), f.readline(), f.readline()
        cli_image = np.flipud(np.frombuffer(f.read(), "<f4").reshape(height, width, 3))
    py_s, image = timed(lambda: lucent.render(lucent.read(path), width=width, height=height))
    assert np.array_equal(image, cli_image), "Python and CLI images differ"
    prepared = lucent.prepare(lucent.read(path), width=width, height=height)
    prepared.render()  # the first render estimates the density
    lights = iter(["top", "left", "right", "back", "bottom", "front-left", "front-right", "top-left", "top-right"] * 9)
    prep_s, _ = timed(lambda: prepared.render(light=next(lights)))

threads = os.environ.get("OMP_NUM_THREADS", str(os.cpu_count()))
print(f"{os.path.basename(path)}, {size}, L_R 100, threads {threads}, median of {runs}:")
print(f"  cli (lucent render, whole process)      {cli_s:7.3f} s")
print(f"  python (read + render, in process)      {py_s:7.3f} s   ({py_s / cli_s:.2f}x the CLI; same image bit for bit)")
print(f"  python prepared.render (another light)  {prep_s:7.3f} s")
