"""phong from Python: load a JSON scene, render it to numpy arrays, write images through
phong's image writer, and compare or validate as `phong compare` and `phong validate` do.

    import phong
    scene = phong.load("scenes/05-all-terms.json")
    image = phong.render(scene, width=320, height=240, layers=True)
    image["color"].shape      # (240, 320, 3), float32, linear RGB
    phong.write("out.png", image)

docs/python.md is the reference, with a worked example (a golden-image test of a shader).
"""

import json as _json
import os as _os
import re as _re
import tempfile as _tempfile
import warnings as _warnings
from collections.abc import Mapping as _Mapping
from dataclasses import dataclass as _dataclass
from typing import Optional as _Optional

from . import _phong
from ._phong import Scene

__all__ = [
    "Diagnostic", "PhongError", "SceneError", "FileError", "ImageWarning", "Scene",
    "load", "render", "write", "read", "compare", "validate", "LAYERS",
]

# The layers render(..., layers=True) returns besides "color", as the EXR writer names them
# (ambient.R, …, normal.X, …, depth.Z, id).
LAYERS = ("ambient", "diffuse", "specular", "normal", "depth", "id")


@_dataclass(frozen=True)
class Diagnostic:
    """One located error, as the loader, the OBJ reader or the image writer reports it.

    location is the whole place as the command line prints it; file, line and column (syntax
    errors: "scene.json:3:14") or pointer (the JSON pointer of a semantic error:
    "scene.json#/objects/2/radius" gives "/objects/2/radius") are its parts."""
    location: str
    message: str
    file: str
    line: _Optional[int] = None
    column: _Optional[int] = None
    pointer: _Optional[str] = None

    def format(self) -> str:
        """The line the command line prints: "LOCATION: error: MESSAGE"."""
        return f"{self.location}: error: {self.message}"

    def __str__(self) -> str:
        return self.format()


_LINE_COLUMN = _re.compile(r"^(.*):(\d+):(\d+)$")
_LINE = _re.compile(r"^(.*):(\d+)$")


def _diagnostic(location: str, message: str) -> Diagnostic:
    hash_at = location.find("#/")
    if hash_at < 0 and location.endswith("#"):
        hash_at = len(location) - 1
    if hash_at >= 0:
        return Diagnostic(location, message, location[:hash_at], pointer=location[hash_at + 1:])
    if m := _LINE_COLUMN.match(location):
        return Diagnostic(location, message, m.group(1), line=int(m.group(2)), column=int(m.group(3)))
    if m := _LINE.match(location):
        return Diagnostic(location, message, m.group(1), line=int(m.group(2)))
    return Diagnostic(location, message, location)


class PhongError(Exception):
    """An error carrying phong's diagnostics; str() is the text the command line prints."""

    def __init__(self, diagnostics):
        self.diagnostics = [d if isinstance(d, Diagnostic) else _diagnostic(*d) for d in diagnostics]
        super().__init__("\n".join(d.format() for d in self.diagnostics))

    def __str__(self) -> str:
        return "\n".join(d.format() for d in self.diagnostics)


class SceneError(PhongError, ValueError):
    """A scene that does not load: every error the loader found, located."""


class FileError(PhongError, OSError):
    """An image or report that could not be read or written."""


class ImageWarning(UserWarning):
    """A warning of phong's image writer, which write() emits through warnings.warn and goes on:
    +inf colour values that an integer format (8 or 16 bits: PNG, TIFF, JPEG) clips to its
    largest sample, as every value above 1 is. location is the file, message the text; str() is
    the line `phong render` prints: "LOCATION: warning: MESSAGE". Filter it as any warning category
    (warnings.simplefilter("error", phong.ImageWarning) makes it an exception, raised once the
    file is written)."""

    def __init__(self, location: str, message: str):
        super().__init__(location, message)  # args stay (location, message): it pickles
        self.location = location
        self.message = message

    def __str__(self) -> str:
        return f"{self.location}: warning: {self.message}"


def load(source, base_dir=None) -> Scene:
    """Loads a scene: a path to a JSON scene file, or a dict in the same format (serialised
    to JSON and loaded as if it were a file). A dict's mesh paths ("file" of a mesh) are
    relative to base_dir, or to the current directory without it, and its diagnostics name
    it "<dict>" (BASE_DIR/<dict> with base_dir). Raises SceneError."""
    if isinstance(source, _Mapping):
        name = "<dict>" if base_dir is None else _os.path.join(_os.fspath(base_dir), "<dict>")
        scene, errors = _phong.load_text(_json.dumps(source), name)
    elif isinstance(source, (str, bytes, _os.PathLike)):
        if base_dir is not None:
            raise ValueError("base_dir applies to a scene given as a dict; a scene file's meshes are relative to "
                             "its own folder")
        scene, errors = _phong.load_file(_os.fsdecode(source))
    else:
        raise TypeError(f"load() takes a path or a dict, not {type(source).__name__}")
    if errors:
        raise SceneError(errors)
    return scene


def _scene(scene) -> Scene:
    return scene if isinstance(scene, Scene) else load(scene)


def render(scene, width=None, height=None, samples=None, threads=0, layers=False) -> dict:
    """Renders a scene (a Scene, or what load() takes) as `phong render` does, at its own
    output size or width × height, with samples × samples per pixel. Returns a dict of
    float32 numpy arrays, row 0 at the top: "color" (H×W×3, linear RGB), and with layers=True
    also "ambient", "diffuse", "specular" (H×W×3, the three terms; color is their sum where a
    sample hits), "normal" (H×W×3, the face-forwarded unit normal at the pixel centre, 0 for
    background), "depth" (H×W, distance along the centre ray, 0 for background) and "id"
    (H×W, float like the EXR's id channel: the object's index in "objects", −1 for
    background). The image is the same bit for bit for every thread count (threads=0: one per
    hardware thread). The GIL is released while it renders."""
    return _phong.render(_scene(scene), width, height, samples, threads, bool(layers))


def write(path, image, bits=0, layers=None) -> None:
    """Writes an image through phong's writer (the format from the extension, as `phong
    render -o` does): image is render()'s dict or an H×W×3 array of linear RGB. bits: 0 (the
    format's default: 8 for PNG and the like, 32 float for EXR), 8 (sRGB-encoded), 16 (linear;
    half in EXR) or 32 (float). layers: write every layer (EXR only, as --layers); None: when
    the dict holds them and the path ends in .exr. The file is replaced only when complete,
    keeping a replaced file's permission bits.
    Raises FileError with the writer's diagnostics. +inf colour values in an integer format
    are written as its largest sample, with one ImageWarning counting them (NaN and −inf, and
    any non-finite value in a float format such as EXR, are errors)."""
    path = _os.fsdecode(path)
    if bits not in (0, 8, 16, 32):
        raise ValueError(f"bits must be 0 (the format's default), 8, 16 or 32, got {bits!r}")
    if isinstance(image, _Mapping):
        if "color" not in image:
            raise ValueError('the image dict has no "color" layer')
        color = image["color"]
        if layers is None:
            layers = all(k in image for k in LAYERS) and path.lower().endswith(".exr")
        extra = dict(image) if layers else None
    else:
        color = image
        if layers:
            raise ValueError("layers=True needs render()'s dict with every layer, not one array")
        extra = None
    errors, warnings = _phong.write(path, color, extra, bits)
    # Before any error, as `phong render` prints them; stacklevel 2: the warning names the
    # caller's line, not this one.
    for location, message in warnings:
        _warnings.warn(ImageWarning(location, message), stacklevel=2)
    if errors:
        raise FileError(errors)


def read(path) -> dict:
    """Reads an image as phong's comparisons do (values as stored: an 8-bit 255 is 1.0, no
    decoding of sRGB): {"pixels": H×W×C float32, "channels": names as in the file
    ("R", …, "ambient.R", …, "id"), "file_format", "data_type", "color_space"}. Raises FileError."""
    result = _phong.read(_os.fsdecode(path))
    if isinstance(result, list):
        raise FileError(result)
    pixels, channels, file_format, data_type, color_space = result
    return {"pixels": pixels, "channels": channels, "file_format": file_format, "data_type": data_type,
            "color_space": color_space}


def compare(scene, image_path, encoding=None, fail=None, warn=None, fail_percent=0, samples=None, threads=0,
            report_dir=None, diagnose=True) -> dict:
    """Compares another renderer's image of the scene with phong's reference, as `phong
    compare SCENE IMAGE` does (the options are its --encoding, --fail, --warn, --fail-percent,
    --samples, --threads and --report). Returns the report as report.json holds it ("status":
    "PASS", "WARNING", "FAILURE" or "SIZES DIFFER"; "exit_status" the command's exit status; …)
    plus "errors": the located reasons of "SIZES DIFFER" as dicts. Without report_dir nothing
    is written and "files" is empty. Raises SceneError if the scene does not load, FileError if
    the image cannot be read or the report not written."""
    text, errors, status = _phong.compare(_scene(scene), _os.fsdecode(image_path), encoding, fail, warn,
                                          float(fail_percent), samples, threads,
                                          None if report_dir is None else _os.fsdecode(report_dir), bool(diagnose))
    report = _json.loads(text)
    if status == 4:  # unreadable: the image, or the report folder
        raise FileError(errors)
    report["errors"] = [_diagnostic(*e).__dict__.copy() for e in errors]
    if report_dir is None:
        report["files"] = []
    return report


def validate(scene_path, report_dir=None, threads=0, povray_jobs=0, width=None, height=None, samples=None) -> dict:
    """Validates one scene file against POV-Ray 3.7, as `phong validate SCENE` does (POV-Ray
    must be installed), at its own output or the width, height and samples given. Returns
    the scene's report as its report.json holds it ("status": "PASS", "FAIL" or "ERROR",
    "passed", "error", "comparisons", "classes", "findings", …). With report_dir the images and
    reports are written there as --report does (with index.md and index.html); without, the
    work happens in a temporary folder that is removed, and "files" is empty. Raises FileError
    if the reports cannot be written."""
    scene_path = _os.fsdecode(scene_path)
    if report_dir is None:
        with _tempfile.TemporaryDirectory(prefix="phong-validate-") as folder:
            text, errors = _phong.validate(scene_path, folder, False, threads, povray_jobs, width, height, samples)
        report = _json.loads(text)
        report["files"] = []
        return report
    text, errors = _phong.validate(scene_path, _os.fsdecode(report_dir), True, threads, povray_jobs, width, height,
                                   samples)
    if errors:
        raise FileError(errors)
    return _json.loads(text)
