"""normals and planes as the CLI gives them; Ctrl+C; the GIL released."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import lucent
from conftest import data_file, wall_and_floor, write_double_ply


def test_normals_equal_the_cli_normals(lucent_bin, tmp_path):
    xyz, _ = wall_and_floor(8000)
    write_double_ply(tmp_path / "room.ply", xyz)
    subprocess.run([lucent_bin, "normals", str(tmp_path / "room.ply"), "-o", str(tmp_path / "n.ply"), "-q",
                    "--radius", "0.2"], check=True, capture_output=True)
    cloud = lucent.PointCloud(xyz)
    normals = lucent.normals(cloud, radius=0.2)
    assert normals.shape == (8000, 3) and normals.dtype == np.float32
    np.testing.assert_array_equal(normals, lucent.read(tmp_path / "n.ply").normals)
    assert cloud.normals is None  # the cloud is not changed
    # floor points face +-z, wall points +-y (but where the two meet)
    assert np.median(np.abs(normals[:4000, 2])) > 0.999
    assert np.median(np.abs(normals[4000:, 1])) > 0.999


def test_normals_default_radius_knn_and_curvature(lucent_bin, tmp_path):
    xyz, _ = wall_and_floor(5000)
    write_double_ply(tmp_path / "room.ply", xyz)
    subprocess.run([lucent_bin, "normals", str(tmp_path / "room.ply"), "-o", str(tmp_path / "n.ply"), "-q",
                    "--knn", "12", "--curvature"], check=True, capture_output=True)
    normals, curvature = lucent.normals(lucent.PointCloud(xyz), knn=12, curvature=True)
    cli = lucent.read(tmp_path / "n.ply")
    np.testing.assert_array_equal(normals, cli.normals)
    np.testing.assert_array_equal(curvature, cli.attributes["curvature"])
    with pytest.raises(ValueError, match="^radius: radius and knn exclude each other"):
        lucent.normals(lucent.PointCloud(xyz), radius=1, knn=3)
    with pytest.raises(ValueError, match="^knn: must be a positive number"):
        lucent.normals(lucent.PointCloud(xyz), knn=0)


def test_planes_equal_lucent_planes_json(lucent_bin, tmp_path):
    xyz, _ = wall_and_floor(20000)
    write_double_ply(tmp_path / "room.ply", xyz)
    run = subprocess.run([lucent_bin, "planes", str(tmp_path / "room.ply"), "--json", "-q"], check=True,
                         capture_output=True, text=True)
    planes = lucent.planes(lucent.PointCloud(xyz))
    assert planes == json.loads(run.stdout)
    assert sorted(d["kind"] for d in planes["directions"]) == ["horizontal", "vertical"]
    assert planes["up"] == [0.0, 0.0, 1.0]


def test_planes_of_a_real_scan_equal_the_cli(lucent_bin):
    path = data_file("potree_lion_takanawa/lion_takanawa_normals.ply")
    run = subprocess.run([lucent_bin, "planes", str(path), "--json", "-q"], check=True, capture_output=True, text=True)
    assert lucent.planes(lucent.read(path)) == json.loads(run.stdout)


def test_the_gil_is_released_while_rendering():
    xyz, rgb = wall_and_floor(60000)
    cloud = lucent.PointCloud(xyz, rgb=rgb, normals=np.tile([0, 0, 1.0], (60000, 1)))
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    thread = threading.Thread(target=tick)
    thread.start()
    start = time.monotonic()
    lucent.render(cloud, width=256, height=256, repeat=60, threads=1)
    elapsed = time.monotonic() - start
    done.set()
    thread.join()
    during = [t for t in ticks if start < t < start + elapsed]
    # With the GIL held the ticker could not run at all during the render.
    assert elapsed < 0.2 or len(during) >= 0.3 * elapsed / 0.005


def test_ctrl_c_cancels_a_long_render_with_keyboard_interrupt(tmp_path):
    script = tmp_path / "long.py"
    script.write_text(textwrap.dedent("""
        import sys, time, numpy as np, lucent
        rng = np.random.default_rng(1)
        cloud = lucent.PointCloud(rng.random((400000, 3)) * 50, normals=np.tile([0, 0, 1.0], (400000, 1)))
        print("start", flush=True)
        start = time.monotonic()
        try:
            lucent.render(cloud, width=2048, height=2048, repeat=4000, threads=1)
            print("finished", flush=True)
        except KeyboardInterrupt:
            print(f"interrupted after {time.monotonic() - start:.2f}", flush=True)
    """))
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True, env=env)
    assert proc.stdout.readline().strip() == "start"
    time.sleep(1.5)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert out.startswith("interrupted"), out
    assert time.monotonic() - sent < 10  # cancelled, not run to its end
    assert proc.returncode == 0
