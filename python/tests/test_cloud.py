"""lucent.PointCloud: arrays in and out, views and copies, read and write."""
import numpy as np
import pytest

import lucent
from conftest import data_file, wall_and_floor


def test_constructor_chooses_the_readers_origin_and_float_offsets():
    xyz = np.array([[500000.6, 4100000.2, -3.5], [500001.0, 4100001.0, 0.0]])
    cloud = lucent.PointCloud(xyz)
    assert len(cloud) == 2
    np.testing.assert_array_equal(cloud.origin, [500001.0, 4100000.0, -4.0])  # first point rounded
    np.testing.assert_array_equal(cloud.x, np.float32(xyz[:, 0] - 500001.0))
    assert cloud.x.dtype == np.float32
    np.testing.assert_allclose(cloud.xyz, xyz, atol=1e-6)
    explicit = lucent.PointCloud(xyz, origin=(0, 0, 0))
    np.testing.assert_array_equal(explicit.origin, [0, 0, 0])


def test_columns_are_views_and_xyz_is_a_copy():
    xyz, rgb = wall_and_floor(100)
    cloud = lucent.PointCloud(xyz, rgb=rgb, classification=np.full(100, 6, np.uint8))
    view = cloud.z
    view[0] = 42.0
    assert cloud.z[0] == 42.0  # the stored column changed: a view
    assert cloud.xyz[0, 2] == pytest.approx(cloud.origin[2] + 42.0)
    copy = cloud.xyz
    copy[1, 2] = -1.0
    assert cloud.xyz[1, 2] != -1.0  # a copy
    assert cloud.rgba.shape == (100, 4) and cloud.rgba.dtype == np.uint8
    np.testing.assert_array_equal(cloud.rgba[:, :3], rgb)
    assert (cloud.rgba[:, 3] == 255).all()
    classes = cloud.attributes["classification"]
    assert classes.dtype == np.uint8 and (classes == 6).all()
    classes[3] = 2
    assert cloud.attributes["classification"][3] == 2
    assert cloud.normals is None


def test_views_outlive_the_cloud_object():
    xyz, _ = wall_and_floor(50)
    x = lucent.PointCloud(xyz).x
    assert x.shape == (50,) and np.isfinite(x).all()


def test_bad_arrays_are_one_line_errors_naming_the_argument():
    with pytest.raises(ValueError, match=r"^xyz: expected an array of shape \(2, 3\), got \(2, 2\)"):
        lucent.PointCloud(np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"^rgb: "):
        lucent.PointCloud(np.zeros((2, 3)), rgb=np.full((2, 3), 300))
    with pytest.raises(ValueError, match=r"^normals: expected an array of shape \(2, 3\)"):
        lucent.PointCloud(np.zeros((2, 3)), normals=np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"^gps_time: dtype int64 is not a column type.*\.astype"):
        lucent.PointCloud(np.zeros((2, 3)), gps_time=np.zeros(2, np.int64))
    with pytest.raises(ValueError, match=r"^intensity: expected a 1-D array of 2 values"):
        lucent.PointCloud(np.zeros((2, 3)), intensity=np.zeros(3, np.uint16))


def test_write_and_read_back_keep_every_column(tmp_path):
    xyz, rgb = wall_and_floor(1000)
    normals = np.tile(np.float32([0, 0, 1]), (1000, 1))
    cloud = lucent.PointCloud(xyz, rgb=rgb, normals=normals, intensity=np.arange(1000, dtype=np.uint16))
    path = tmp_path / "cloud.ply"
    lucent.write(path, cloud)
    back = lucent.read(path)
    assert len(back) == 1000
    np.testing.assert_allclose(back.xyz, cloud.xyz, atol=1e-3)
    np.testing.assert_array_equal(back.rgba, cloud.rgba)
    np.testing.assert_array_equal(back.normals, normals)
    np.testing.assert_array_equal(back.attributes["intensity"], np.arange(1000, dtype=np.uint16))


def test_read_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat nonsense\n")
    with pytest.raises(ValueError, match="bad.ply"):
        lucent.read(bad)
    with pytest.raises(ValueError, match="missing.las"):
        lucent.read(tmp_path / "missing.las")


def test_read_keeps_the_crs_and_origin_of_a_las_scan():
    cloud = lucent.read(data_file("pdal_autzen/autzen_trim.las"))
    assert len(cloud) > 100000
    assert cloud.crs is not None and cloud.crs["description"]
    assert abs(cloud.origin[0]) > 1000  # UTM-scale coordinates kept in the float64 origin
    assert "intensity" in cloud.attributes
