"""phong.write through the project's writer, and phong.read back."""

import json
import os
import pickle
import subprocess
import warnings

import numpy as np
import pytest

import phong
from phong_test_support import sphere_scene


def ramp(h=4, w=5):
    v = np.linspace(-0.1, 1.2, h * w * 3, dtype=np.float32).reshape(h, w, 3)
    return v


def test_16_bit_png_holds_linear_values_rounded_to_65535ths(tmp_path):
    image = ramp()
    phong.write(tmp_path / "a.png", image, bits=16)
    data = phong.read(tmp_path / "a.png")
    assert data["data_type"] == "uint16" and data["file_format"] == "png" and data["channels"] == ["R", "G", "B"]
    # image_io.h: integer formats hold [0, 1] clipped, rounded to nearest; 16-bit is linear.
    expected = np.round(np.clip(image.astype(np.float64), 0, 1) * 65535) / 65535
    np.testing.assert_allclose(data["pixels"], expected, rtol=0, atol=1e-7)


def test_8_bit_png_is_srgb_encoded(tmp_path):
    image = ramp()
    phong.write(tmp_path / "a.png", {"color": image})
    data = phong.read(tmp_path / "a.png")
    assert data["data_type"] == "uint8"
    v = np.clip(image.astype(np.float64), 0, 1)
    srgb = np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)
    np.testing.assert_allclose(data["pixels"], np.round(srgb * 255) / 255, rtol=0, atol=1 / 255 + 1e-7)


def test_float_exr_keeps_values_exactly(tmp_path):
    image = ramp()
    phong.write(tmp_path / "a.exr", image)
    assert phong.read(tmp_path / "a.exr")["pixels"].tobytes() == image.tobytes()


def test_failures_carry_the_writers_diagnostics(tmp_path):
    bad = ramp()
    bad[1, 2, 0] = np.nan
    with pytest.raises(phong.FileError) as caught:
        phong.write(tmp_path / "a.exr", bad)
    assert isinstance(caught.value, OSError)
    [d] = caught.value.diagnostics
    assert d.file == str(tmp_path / "a.exr") and "at pixel (2, 1)" in d.message
    assert not (tmp_path / "a.exr").exists()
    with pytest.raises(phong.FileError, match="no folder"):
        phong.write(tmp_path / "no" / "such.png", ramp())
    with pytest.raises(phong.FileError, match="OpenEXR"):
        phong.write(tmp_path / "a.png", phong.render(sphere_scene(width=8, height=6), layers=True), layers=True)
    with pytest.raises(phong.FileError):
        phong.read(tmp_path / "missing.png")
    assert list(tmp_path.iterdir()) == []


def test_wrong_shapes_and_bits_are_value_errors(tmp_path):
    with pytest.raises(ValueError):
        phong.write(tmp_path / "a.png", np.zeros((4, 5)))
    with pytest.raises(ValueError):
        phong.write(tmp_path / "a.png", ramp(), bits=12)
    with pytest.raises(ValueError, match='"depth"'):
        layers = {"color": ramp(), **{k: ramp() for k in phong.LAYERS}}
        phong.write(tmp_path / "a.exr", layers)


# tests/cli's scene for the same warning: a light of intensity 1e308 is finite in double, but
# the pixels it lights are +inf once stored as float.
INF_SCENE = {"format": "phong-scene", "version": 1, "output": {"width": 16, "height": 12},
             "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
             "lights": [{"type": "point", "position": [5, 5, 5], "intensity": [1e308, 1, 1]}],
             "materials": {"m": {"color": [1, 1, 1], "kd": 0.7}},
             "objects": [{"type": "sphere", "radius": 1, "material": "m"}]}


def test_plus_infinity_clipped_by_an_integer_format_warns_as_the_command_line_does(tmp_path):
    image = phong.render(INF_SCENE)
    assert np.isposinf(image["color"]).any()
    for name, bits, largest in (("a.png", 0, 255), ("b.png", 16, 65535)):
        path = tmp_path / name
        with pytest.warns(phong.ImageWarning) as caught:
            phong.write(path, image, bits=bits)
        [w] = caught.list  # one warning counting every clipped value
        assert w.category is phong.ImageWarning and issubclass(w.category, UserWarning)
        assert w.filename == __file__  # stacklevel: the caller's line, not phong's
        assert w.message.location == str(path)
        assert "colour values are +inf (the first: channel R of pixel (" in w.message.message
        assert f"written as {largest}, the largest sample" in w.message.message
        # The line `phong render` prints for the same scene and file, byte for byte.
        scene_file = tmp_path / "inf.json"
        scene_file.write_text(json.dumps(INF_SCENE))
        cli = subprocess.run([os.environ["PHONG_EXECUTABLE"], "render", str(scene_file), "-o", str(path),
                              "--bits", str(bits or 8)], capture_output=True, text=True)
        assert cli.returncode == 0, cli.stderr
        assert str(w.message) + "\n" == cli.stderr
        assert phong.read(path)["pixels"].max() == 1.0  # the largest sample, written
    again = pickle.loads(pickle.dumps(w.message))
    assert (again.location, again.message, str(again)) == (w.message.location, w.message.message, str(w.message))


def test_a_finite_image_and_a_float_output_do_not_warn(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any warning fails the test
        phong.write(tmp_path / "a.png", ramp())
        phong.write(tmp_path / "a.exr", ramp())
        # EXR holds floats: +inf is refused there (an error, the file not written), never clipped.
        with pytest.raises(phong.FileError, match=r"refusing to write a non-finite value \(inf\)"):
            phong.write(tmp_path / "b.exr", phong.render(INF_SCENE))
    assert not (tmp_path / "b.exr").exists()
