"""The numpy path and the CLI give the same image bit for bit."""
import subprocess
import zlib
import warnings

import numpy as np
import pytest

import lucent
from conftest import cli_render, data_file, read_pfm, wall_and_floor, write_double_ply

SMALL = dict(width=96, height=72, repeat=12)
SMALL_CLI = ["--size", "96x72", "--repeat", "12"]


def assert_same_image(a, b):
    assert a.shape == b.shape and a.dtype == np.float32 and b.dtype == np.float32
    assert a.max() > 0  # something was drawn
    np.testing.assert_array_equal(a, b)


def test_an_array_renders_as_the_cli_renders_its_double_ply(lucent_bin, tmp_path):
    xyz, rgb = wall_and_floor()
    write_double_ply(tmp_path / "room.ply", xyz, rgb)
    cli = cli_render(lucent_bin, tmp_path / "room.ply", tmp_path / "cli.pfm", *SMALL_CLI)
    image = lucent.render(lucent.PointCloud(xyz, rgb=rgb), **SMALL)
    assert image.shape == (72, 96, 3)
    assert_same_image(image, cli)


@pytest.mark.parametrize(
    "options, flags",
    [
        (dict(light="walls", bg="white", opacity=0.5), ["--light", "walls", "--bg", "white", "--opacity", "0.5"]),
        (dict(eye=(500003.0, 4099990.0, 130.0), look_at="500003,4100002,121", fov=30.0, point_size=2),
         ["--eye", "500003,4099990,130", "--look-at", "500003,4100002,121", "--fov", "30", "--point-size", "2"]),
        (dict(opacity=None, shading=False, color="height", seed=5),
         ["--natural-density", "--no-shading", "--color", "height", "--seed", "5"]),
        (dict(ortho=True, light=(0.2, -1, 0.5), light_space="world", kd=0.5, ka=0.5),
         ["--ortho", "--light", "0.2,-1,0.5", "--light-space", "world", "--kd", "0.5", "--ka", "0.5"]),
        (dict(ortho=True, scale="1:200", dpi=100, view_from="top", scale_bar=True),
         ["--ortho", "--scale", "1:200", "--dpi", "100", "--view-from", "top", "--scale-bar"]),
        (dict(cross_section=0.0004, m_per_px=None), ["--cross-section", "0.0004"]),
        (dict(clip_box=[(500000.25, 4100000.75, 120, 500003.25, 4100005, 124), "500004,4100000,120,500006.5,4100005,124"],
              clip_slab="z:120.4:2", section="1,0,0:500005.5", edges=True, edge_color=(1, 0, 0)),
         ["--clip-box", "500000.25,4100000.75,120,500003.25,4100005,124", "--clip-box",
          "500004,4100000,120,500006.5,4100005,124", "--clip-slab", "z:120.4:2", "--section", "1,0,0:500005.5",
          "--edges", "--edge-color", "1,0,0"]),
    ],
)
def test_options_match_the_cli_flags(lucent_bin, tmp_path, options, flags):
    xyz, rgb = wall_and_floor(12000)
    write_double_ply(tmp_path / "room.ply", xyz, rgb)
    cli = cli_render(lucent_bin, tmp_path / "room.ply", tmp_path / "cli.pfm", *SMALL_CLI, *flags)
    assert_same_image(lucent.render(lucent.PointCloud(xyz, rgb=rgb), **SMALL, **options), cli)


def test_a_list_of_clouds_renders_as_the_cli_renders_its_files(lucent_bin, tmp_path):
    xyz, rgb = wall_and_floor(12000)
    first, second = xyz[:8000], xyz[8000:] + [0, 0, 0.5]
    write_double_ply(tmp_path / "a.ply", first, rgb[:8000])
    write_double_ply(tmp_path / "b.ply", second)
    cli = cli_render(lucent_bin, [tmp_path / "a.ply", tmp_path / "b.ply"], tmp_path / "cli.pfm", *SMALL_CLI,
                     "--opacity", "0.2,0.7")
    clouds = [lucent.PointCloud(first, rgb=rgb[:8000]), lucent.PointCloud(second)]
    assert_same_image(lucent.render(clouds, **SMALL, opacity=[0.2, 0.7]), cli)


# One file of each format Lucent reads, as read by lucent.read and by `lucent render`.
FORMATS = [
    "pdal_small_las/sample_c.las",
    "laz_samples/autzen_trim.laz",
    "potree_lion_takanawa/lion_takanawa_normals.ply",
    "pcl_bunny/bun0.pcd",
    "pdal_pts_text/autzen.pts",
    "pdal_e57_tiny/A4.e57",
]


@pytest.mark.parametrize("relative", FORMATS)
def test_read_then_render_equals_the_cli_on_the_file(lucent_bin, tmp_path, relative):
    path = data_file(relative)
    run = subprocess.run([lucent_bin, "render", str(path), "-o", str(tmp_path / "cli.pfm"), "-q", *SMALL_CLI],
                         capture_output=True, text=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", lucent.LucentWarning)
        if run.returncode != 0:  # a format this build cannot read: the same one-line error
            with pytest.raises(ValueError) as error:
                lucent.read(path)
            assert "lucent: " + str(error.value) == run.stderr.strip()
            return
        image = lucent.render(lucent.read(path), **SMALL)
    assert_same_image(image, read_pfm(tmp_path / "cli.pfm"))


def test_spbr_file_header_settings_apply_as_in_the_cli(lucent_bin, tmp_path):
    xyz, rgb = wall_and_floor(6000)
    (tmp_path / "room.spbr").write_text(
        "#/SPBR_ASCII_Data\n#/RepeatLevel 6\n#/BGColorRGBByte 20 40 60\n#/ImageResolution 64\n#/EndHeader\n"
        + "".join(f"{x!r} {y!r} {z!r} 0 0 1 {r} {g} {b}\n" for (x, y, z), (r, g, b) in zip(xyz, rgb)))
    cli = cli_render(lucent_bin, tmp_path / "room.spbr", tmp_path / "cli.pfm", "--kd", "0.6")
    image = lucent.render(lucent.read(tmp_path / "room.spbr"), kd=0.6)
    assert image.shape == (64, 64, 3)
    assert_same_image(image, cli)


def test_prepared_cloud_renders_each_frame_as_the_cli_without_preparing_again(lucent_bin, tmp_path):
    xyz, rgb = wall_and_floor(12000)
    write_double_ply(tmp_path / "room.ply", xyz, rgb)
    with pytest.warns(lucent.LucentWarning, match="no normals: estimated"):
        prepared = lucent.prepare(lucent.PointCloud(xyz, rgb=rgb), **SMALL)
    for options, flags in [({}, []), (dict(light="floors", bg="#336699"), ["--light", "floors", "--bg", "#336699"]),
                           (dict(eye="500010,4100010,130"), ["--eye", "500010,4100010,130"])]:
        with warnings.catch_warnings():
            warnings.simplefilter("error", lucent.LucentWarning)  # no second normal estimate
            image = prepared.render(**options)
        cli = cli_render(lucent_bin, tmp_path / "room.ply", tmp_path / "cli.pfm", *SMALL_CLI, *flags)
        assert_same_image(image, cli)
    assert prepared.report["command"].startswith("lucent render --size 96x72")


def test_prepared_refuses_options_that_change_the_preparation():
    xyz, rgb = wall_and_floor(3000)
    prepared = lucent.prepare(lucent.PointCloud(xyz, rgb=rgb, normals=np.tile([0, 0, 1.0], (3000, 1))), **SMALL)
    with pytest.raises(ValueError, match="^color: differs from what the cloud was prepared with"):
        prepared.render(color="height")
    with pytest.raises(ValueError, match="^up: "):
        prepared.render(up=(0, 1, 0))


def test_errors_name_the_keyword():
    cloud = lucent.PointCloud(wall_and_floor(500)[0])
    with pytest.raises(ValueError, match=r"^opacity: must lie in \(0, 1\), got 2"):
        lucent.render(cloud, opacity=2)
    with pytest.raises(ValueError, match=r"^look_at: expected three comma-separated numbers"):
        lucent.render(cloud, look_at=(1, 2))
    with pytest.raises(ValueError, match=r"^light: "):
        lucent.render(cloud, light="sideways")
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'colour'"):
        lucent.render(cloud, colour="rgb")
    with pytest.raises(TypeError, match=r"^repeat: expected an integer"):
        lucent.render(cloud, repeat=2.5)
    with pytest.raises(ValueError, match=r"^size: 0x10 is out of range"):
        lucent.render(cloud, width=0, height=10)


def test_save_png_writes_what_the_cli_writes(lucent_bin, tmp_path):
    xyz, rgb = wall_and_floor(8000)
    write_double_ply(tmp_path / "room.ply", xyz, rgb)
    subprocess.run([lucent_bin, "render", str(tmp_path / "room.ply"), "-o", str(tmp_path / "cli.png"), "-q",
                    *SMALL_CLI], check=True)
    image = lucent.render(lucent.PointCloud(xyz, rgb=rgb), **SMALL)
    lucent.save_png(tmp_path / "py.png", image)
    lucent.save_png(tmp_path / "py.pfm", image)
    np.testing.assert_array_equal(read_pfm(tmp_path / "py.pfm"), image)
    # The same pixels as the CLI's PNG (which also carries text chunks describing the render).
    assert png_pixels(tmp_path / "py.png") == png_pixels(tmp_path / "cli.png")


def png_pixels(path):
    """The decompressed IDAT stream of a PNG: its filtered scanlines."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat = 8, b""
    while pos < len(data):
        length = int.from_bytes(data[pos:pos + 4], "big")
        if data[pos + 4:pos + 8] == b"IDAT":
            idat += data[pos + 8:pos + 8 + length]
        pos += 12 + length
    return zlib.decompress(idat)


def test_empty_input_and_bad_outputs_are_one_line_errors(tmp_path):
    with pytest.raises(ValueError, match="^the cloud: no points to render$"):
        lucent.render(lucent.PointCloud(np.zeros((0, 3))))
    with pytest.raises(ValueError, match="^clouds: no cloud given$"):
        lucent.render([])
    with pytest.raises(ValueError, match=r"x\.jpg: output must end in \.png or \.pfm"):
        lucent.save_png(tmp_path / "x.jpg", np.zeros((2, 2, 3), np.float32))
    assert not (tmp_path / "x.jpg").exists()


def test_a_photo_background_renders_as_the_cli_renders_it(lucent_bin, tmp_path):
    xyz, rgb = wall_and_floor(12000)
    write_double_ply(tmp_path / "room.ply", xyz, rgb)
    photo = tmp_path / "photo.png"
    lucent.save_png(photo, np.random.default_rng(3).random((40, 60, 3)).astype(np.float32))
    cli = cli_render(lucent_bin, tmp_path / "room.ply", tmp_path / "cli.pfm", *SMALL_CLI, "--bg-image", str(photo),
                     "--bg-fit", "contain", "--bg-dim", "0.25", "--bg", "0.1,0.2,0.3")
    image = lucent.render(lucent.PointCloud(xyz, rgb=rgb), **SMALL, bg_image=photo, bg_fit="contain", bg_dim=0.25,
                          bg=(0.1, 0.2, 0.3))
    assert_same_image(image, cli)
    # contain: the 60x40 photo fills the 96x72 image's width, with bars of --bg above and below it
    assert np.allclose(image[0, 0], [0.1, 0.2, 0.3]) and not np.allclose(image[36, 0], [0.1, 0.2, 0.3])
