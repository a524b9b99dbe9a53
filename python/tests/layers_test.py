"""render(..., layers=True): shapes, dtypes and values of every layer, and the same data as the
EXR layers that `phong render --layers` and phong.write write."""

import os
import subprocess

import numpy as np

import phong
from phong_test_support import SCENES, camera_rays, phong_sphere, sphere_scene


def test_shapes_and_dtypes():
    image = phong.render(sphere_scene(width=40, height=30), layers=True)
    assert set(image) == {"color", *phong.LAYERS}
    for name in ("color", "ambient", "diffuse", "specular", "normal"):
        assert image[name].shape == (30, 40, 3) and image[name].dtype == np.float32, name
    for name in ("depth", "id"):
        assert image[name].shape == (30, 40) and image[name].dtype == np.float32, name
    assert all(image[name].flags.c_contiguous for name in image)


def test_normal_depth_and_id_at_the_pixel_centres():
    scene = sphere_scene(width=40, height=30)
    image = phong.render(scene, layers=True)
    hit = phong_sphere(scene)[0]
    eye, d = camera_rays(scene)
    # The nearest root of |eye + t·d| = 1 (unit sphere at the origin).
    b = np.einsum("ijk,k->ij", d, eye)
    t = -b - np.sqrt(np.where(hit, b * b - (eye @ eye - 1), 0))
    normal = eye + t[..., None] * d  # unit, outward, facing the camera on the near side
    np.testing.assert_array_equal(image["id"], np.where(hit, 0.0, -1.0))
    np.testing.assert_allclose(image["depth"], np.where(hit, t, 0), rtol=0, atol=1e-5)
    np.testing.assert_allclose(image["normal"], np.where(hit[..., None], normal, 0), rtol=0, atol=1e-5)
    # color = ambient + diffuse + specular where the (single) sample hits.
    total = image["ambient"] + image["diffuse"] + image["specular"]
    np.testing.assert_allclose(image["color"][hit], total[hit], rtol=1e-6)


def test_the_same_data_as_the_exr_layers(tmp_path):
    """phong render --layers writes float EXR channels ambient.R … id; each equals the array."""
    path = os.path.join(SCENES, "05-all-terms.json")
    exr = tmp_path / "cli.exr"
    subprocess.run([os.environ["PHONG_EXECUTABLE"], "render", path, "-o", str(exr), "--layers", "--width", "32",
                    "--height", "24", "--no-warnings"], check=True)
    image = phong.render(path, width=32, height=24, layers=True)
    ours = tmp_path / "python.exr"
    phong.write(ours, image)  # a dict with every layer and an .exr path: layers written
    for written in (exr, ours):
        data = phong.read(written)
        channels = data["channels"]
        assert channels[:3] == ["R", "G", "B"] and data["data_type"] == "float"
        pixels = data["pixels"]
        np.testing.assert_array_equal(pixels[..., 0:3], image["color"])
        for name, names in (("ambient", "RGB"), ("diffuse", "RGB"), ("specular", "RGB"), ("normal", "XYZ")):
            for k, c in enumerate(names):
                np.testing.assert_array_equal(pixels[..., channels.index(f"{name}.{c}")], image[name][..., k])
        np.testing.assert_array_equal(pixels[..., channels.index("depth.Z")], image["depth"])
        np.testing.assert_array_equal(pixels[..., channels.index("id")], image["id"])

