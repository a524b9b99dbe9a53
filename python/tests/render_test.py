"""phong.render against the Phong equation computed here from the scene's geometry."""

import numpy as np

import phong
from phong_test_support import phong_sphere, sphere_scene


def test_every_pixel_is_the_equation():
    scene = sphere_scene()
    image = phong.render(phong.load(scene), layers=True)
    hit, ambient, diffuse, specular = phong_sphere(scene)
    assert 500 < hit.sum() < hit.size  # the sphere and the background are both in view
    expected = np.where(hit[..., None], ambient + diffuse + specular, np.array(scene["background"]))
    color = image["color"]
    assert color.dtype == np.float32 and color.shape == (48, 64, 3)
    # float32 storage of a double computation: a few ULPs of values up to ~1.3; the rim
    # pixels, where the ray grazes the sphere, are excluded from nothing.
    np.testing.assert_allclose(color, expected, rtol=0, atol=2e-6)
    for name, term in (("ambient", ambient), ("diffuse", diffuse), ("specular", specular)):
        np.testing.assert_allclose(image[name], np.where(hit[..., None], term, 0), rtol=0, atol=2e-6, err_msg=name)
    # Both terms really occur: a highlight and a terminator are in view.
    assert (specular[hit] > 0.1).any() and (diffuse[hit] == 0).any()


def test_pixel_colour_spelled_out():
    """One pixel, the sum written term by term (the docs' formula)."""
    scene = sphere_scene()
    image = phong.render(scene)
    hit, ambient, diffuse, specular = phong_sphere(scene)
    y, x = 20, 36  # on the lit side of the sphere
    assert hit[y, x] and diffuse[y, x].max() > 0
    ia, ka, o = np.array(scene["ambient"]), 0.3, np.array([0.9, 0.5, 0.3])
    np.testing.assert_allclose(ambient[y, x], ia * ka * o)
    np.testing.assert_allclose(image["color"][y, x], ambient[y, x] + diffuse[y, x] + specular[y, x], atol=2e-6)


def test_size_and_samples_overrides():
    scene = phong.load(sphere_scene())
    assert (scene.width, scene.height, scene.samples) == (64, 48, 1)
    small = phong.render(scene, width=16, height=12)
    assert small["color"].shape == (12, 16, 3) and set(small) == {"color"}
    # 2×2 samples: each pixel is the mean of its four samples, the renders of a 2× image's
    # pixel centres (render.h: sample (k, l) of pixel (i, j) is pixel (2i+k, 2j+l) at 2W×2H).
    fine = phong.render(scene, width=32, height=24)["color"].astype(np.float64)
    ss = phong.render(scene, width=16, height=12, samples=2)["color"]
    mean = fine.reshape(12, 2, 16, 2, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(ss, mean, rtol=0, atol=1e-6)


def test_bad_arguments_are_value_errors():
    scene = phong.load(sphere_scene())
    for kwargs in ({"width": 0}, {"height": 20000}, {"samples": 65}, {"threads": -1}):
        try:
            phong.render(scene, **kwargs)
        except ValueError as e:
            assert str(e)
        else:
            raise AssertionError(f"accepted {kwargs}")
