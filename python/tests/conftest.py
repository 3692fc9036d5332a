"""Shared helpers: the lucent binary, the real scans folder, PFM reading, CLI runs."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import lucent

HERE = pathlib.Path(__file__).resolve().parent
SOURCE = pathlib.Path(os.environ.get("LUCENT_SOURCE_DIR", HERE.parents[1]))
DATA = pathlib.Path(os.environ.get("LUCENT_SHARED_DATA_DIR", SOURCE.parent / "shared" / "data"))


@pytest.fixture(scope="session")
def lucent_bin():
    path = os.environ.get("LUCENT_BIN")
    if not path or not os.path.exists(path):
        pytest.skip("LUCENT_BIN (the lucent binary) not set: run through ctest")
    return path


def data_file(relative):
    path = DATA / relative
    if not path.exists():
        pytest.skip(f"{path} absent (real scans live in ../shared/data beside the checkout)")
    return path


def read_pfm(path):
    """The PFM as an (H, W, 3) float32 array, rows top to bottom."""
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        width, height = (int(v) for v in f.readline().split())
        scale = float(f.readline())
        dtype = "<f4" if scale < 0 else ">f4"
        values = np.frombuffer(f.read(), dtype=dtype)
    assert values.size == width * height * 3
    return np.flipud(values.reshape(height, width, 3)).astype(np.float32)


def cli_render(lucent_bin, inputs, out, *options):
    """`lucent render INPUTS -o OUT.pfm OPTIONS`, the image as an array."""
    inputs = [str(p) for p in (inputs if isinstance(inputs, (list, tuple)) else [inputs])]
    subprocess.run([lucent_bin, "render", *inputs, "-o", str(out), "-q", *options], check=True)
    return read_pfm(out)


def write_double_ply(path, xyz, rgb=None):
    """A binary PLY with float64 positions (and uchar colour), written by numpy."""
    n = len(xyz)
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {n}",
              "property double x", "property double y", "property double z"]
    fields = [("x", "<f8"), ("y", "<f8"), ("z", "<f8")]
    if rgb is not None:
        header += ["property uchar red", "property uchar green", "property uchar blue"]
        fields += [("r", "u1"), ("g", "u1"), ("b", "u1")]
    header.append("end_header")
    records = np.empty(n, dtype=fields)
    records["x"], records["y"], records["z"] = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    if rgb is not None:
        records["r"], records["g"], records["b"] = rgb[:, 0], rgb[:, 1], rgb[:, 2]
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode())
        f.write(records.tobytes())


def wall_and_floor(n=30000, seed=7, offset=(500000.25, 4100000.75, 120.5)):
    """A floor and a wall of a room far from the origin (UTM-like coordinates)."""
    rng = np.random.default_rng(seed)
    half = n // 2
    floor = np.column_stack([rng.random(half) * 6, rng.random(half) * 4, np.zeros(half)])
    wall = np.column_stack([rng.random(n - half) * 6, np.full(n - half, 4.0), rng.random(n - half) * 3])
    xyz = np.vstack([floor, wall]) + np.asarray(offset)
    rgb = rng.integers(0, 256, size=(n, 3), dtype=np.uint8)
    return xyz, rgb
