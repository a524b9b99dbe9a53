"""phong.load: files and dicts, and the located diagnostics of a scene that does not load."""

import json
import os
import subprocess

import pytest

import phong
from phong_test_support import SCENES, sphere_scene


def test_load_a_file():
    scene = phong.load(os.path.join(SCENES, "01-ambient.json"))
    assert isinstance(scene, phong.Scene)
    assert (scene.width, scene.height, scene.samples) == (480, 360, 1)
    assert scene.object_names == ["ball", "floor"] and scene.object_kinds == ["sphere", "plane"]
    assert scene.source.name == "01-ambient.json"  # a pathlib.Path


def test_a_bad_key_names_its_json_pointer():
    bad = sphere_scene()
    bad["objects"][0]["raduis"] = 1
    del bad["objects"][0]["radius"]
    with pytest.raises(phong.SceneError) as caught:
        phong.load(bad)
    e = caught.value
    assert isinstance(e, ValueError)
    [d] = e.diagnostics
    assert d.file == "<dict>" and d.pointer == "/objects/0" and d.line is None
    assert d.message == 'unknown key "raduis" (did you mean "radius"?)'
    assert str(e) == '<dict>#/objects/0: error: unknown key "raduis" (did you mean "radius"?)'


def test_every_error_is_reported_in_document_order():
    bad = sphere_scene()
    bad["camera"]["fov"] = 200
    bad["objects"][0]["radius"] = -1
    with pytest.raises(phong.SceneError) as caught:
        phong.load(bad)
    assert [d.pointer for d in caught.value.diagnostics] == ["/camera/fov", "/objects/0/radius"]


def test_a_syntax_error_has_line_and_column(tmp_path):
    path = tmp_path / "s.json"
    path.write_text('{\n  "format": "phong-scene",\n  "version": 1,,\n}\n')
    with pytest.raises(phong.SceneError) as caught:
        phong.load(path)
    [d] = caught.value.diagnostics
    assert (d.file, d.line, d.column, d.pointer) == (str(path), 3, 16, None)
    assert d.message.startswith("syntax error: unexpected")


def test_str_is_what_the_command_line_prints(tmp_path):
    """The same text as `phong render`'s stderr for the same file."""
    bad = sphere_scene()
    bad["objects"][0]["radius"] = -1
    bad["lights"][0]["intensity"] = [1, -1, 1]
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    with pytest.raises(phong.SceneError) as caught:
        phong.load(str(path))
    cli = subprocess.run([os.environ["PHONG_EXECUTABLE"], "render", str(path), "-o", str(tmp_path / "o.png")],
                         capture_output=True, text=True)
    assert cli.returncode == 1
    assert str(caught.value) + "\n" == cli.stderr
    assert len(caught.value.diagnostics) == 2


def test_a_dicts_meshes_are_relative_to_base_dir(tmp_path):
    (tmp_path / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    scene = sphere_scene()
    scene["objects"].append({"type": "mesh", "file": "tri.obj", "material": "m"})
    assert phong.load(scene, base_dir=tmp_path).object_kinds == ["sphere", "mesh"]
    # Without base_dir the path is relative to the current directory, where there is no tri.obj.
    with pytest.raises(phong.SceneError) as caught:
        phong.load(scene)
    [d] = caught.value.diagnostics
    assert d.pointer == "/objects/1/file" and "cannot read mesh file \"tri.obj\"" in d.message
    old = os.getcwd()
    try:
        os.chdir(tmp_path)
        assert phong.load(scene).object_kinds == ["sphere", "mesh"]
    finally:
        os.chdir(old)


def test_wrong_arguments():
    with pytest.raises(TypeError):
        phong.load(42)
    with pytest.raises(ValueError):
        phong.load(os.path.join(SCENES, "01-ambient.json"), base_dir="/tmp")
