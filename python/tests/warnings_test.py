"""Scene.warnings(): the warnings `phong render` prints, as dicts."""

import phong
from phong_test_support import sphere_scene


def test_a_tiny_fov_warns_at_its_pointer():
    scene = sphere_scene()
    scene["camera"]["fov"] = 0.6
    [w] = phong.load(scene).warnings()
    assert w["code"] == "fov_in_degrees" and w["location"] == "<dict>#/camera/fov"
    assert w["text"] == w["location"] + ": warning: " + w["message"] and "fov is in degrees" in w["message"]


def test_a_sound_scene_has_none():
    assert phong.load(sphere_scene()).warnings() == []
