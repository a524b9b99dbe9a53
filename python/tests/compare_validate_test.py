"""phong.compare and phong.validate return the content of their report.json."""

import json
import os
import shutil

import numpy as np
import pytest

import phong
from phong_test_support import SCENES, sphere_scene


def test_compare_passes_phongs_own_image_and_fails_a_wrong_one(tmp_path):
    scene = phong.load(sphere_scene())
    image = phong.render(scene)
    phong.write(tmp_path / "good.png", image, bits=16)
    report = phong.compare(scene, tmp_path / "good.png")
    assert report["format"] == "phong-compare-report"
    assert (report["status"], report["exit_status"]) == ("PASS", 0)
    # At most 1 LSB: the file holds phong's float32 values rounded, compare rounds its double
    # reference, and a value within float rounding of a half step may round either way.
    assert report["stats"]["max_lsb"] <= 1 and report["interior_pixels"] > 0 and report["files"] == []

    wrong = image["color"].copy()
    wrong[10:20, 10:40] *= 1.05  # 5 % brighter: hundreds of 16-bit LSB
    phong.write(tmp_path / "wrong.png", wrong, bits=16)
    folder = tmp_path / "report"
    report = phong.compare(scene, tmp_path / "wrong.png", report_dir=folder)
    assert (report["status"], report["exit_status"]) == ("FAILURE", 2)
    assert report["stats"]["pixels_over_fail"] > 0 and report["worst"]
    on_disk = json.loads((folder / "report.json").read_text())
    report.pop("errors")
    assert report == on_disk  # the same content as the report the command writes


def test_compare_sizes_differ_and_unreadable(tmp_path):
    scene = phong.load(sphere_scene())
    phong.write(tmp_path / "square.png", np.zeros((40, 40, 3), np.float32))
    report = phong.compare(scene, tmp_path / "square.png")
    assert (report["status"], report["exit_status"]) == ("SIZES DIFFER", 3)
    assert "render the image at the scene's aspect ratio" in report["errors"][0]["message"]
    with pytest.raises(phong.FileError):
        phong.compare(scene, tmp_path / "missing.png")
    with pytest.raises(phong.SceneError):
        phong.compare({"format": "phong-scene"}, tmp_path / "square.png")


@pytest.mark.skipif(shutil.which("povray") is None, reason="POV-Ray is not installed")
def test_validate_one_bundled_scene(tmp_path):
    scene = os.path.join(SCENES, "validation", "01-sphere-plane.json")
    folder = tmp_path / "report"
    report = phong.validate(scene, report_dir=folder, width=80, height=60)
    assert report["format"] == "phong-validation-report"
    assert (report["status"], report["passed"], report["error"]) == ("PASS", True, "")
    assert (report["width"], report["height"]) == (80, 60)
    names = [c["name"] for c in report["comparisons"]]
    assert "image" in names and "ambient" in names and all(c["passed"] for c in report["comparisons"])
    on_disk = json.loads((folder / report["name"] / "report.json").read_text())
    assert report == on_disk
    assert (folder / "index.html").exists()
    # Without a folder: the same verdict, nothing left behind.
    quick = phong.validate(scene, width=80, height=60)
    assert quick["status"] == "PASS" and quick["files"] == []


def test_validate_reports_a_scene_it_cannot_load(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    report = phong.validate(bad)
    assert report["status"] == "ERROR" and "syntax error" in report["error"]
