#!/usr/bin/python3
"""Checks scenes/phong-scene.schema.json against the scenes: every bundled scene (scenes/**/*.json)
and every valid test scene must validate, and every structurally invalid scene of the loader's
catalogue (tests/scene/invalid/) must be rejected, so this test can fail. The catalogue's files
that only the loader can reject (duplicate keys, cross-field rules, mesh files) are listed in
LOADER_ONLY; the test also fails if one of those is rejected, to keep the list honest.

Usage: validate_schema.py --schema FILE --valid DIR... --invalid DIR
"""
import argparse
import json
import math
import pathlib
import sys

try:
    import jsonschema
    from jsonschema import Draft202012Validator
except ImportError:
    sys.exit("validate_schema.py: the Python module jsonschema (>= 4, with Draft 2020-12) is "
             "missing: apt-get install python3-jsonschema, and run it with /usr/bin/python3")

# Invalid for the loader, valid for the schema: rules a JSON Schema cannot state.
LOADER_ONLY = {
    "default_up_parallel_to_view",     # up must not be parallel to look_at - position
    "up_parallel_to_view",
    "look_at_equals_position",
    "duplicate_key",                   # Python's json keeps the last of duplicate keys
    "duplicate_top_level_key",
    "unknown_material",                # names must refer to "materials"
    "unknown_material_no_hint",
    "box_min_not_below_max",
    "zero_area_triangle",
    "cylinder_base_equals_cap",        # base != cap: a schema cannot compare two values
    "cone_base_equals_cap",
    "cylinder_axis_overflows",         # |cap - base| must be a finite double
    "disc_hole_not_below_radius",      # hole_radius < radius
    "mesh_index_out_of_range",         # indices < len(positions)
    "mesh_normals_count_mismatch",     # len(normals) == len(positions)
    "singular_matrix",
    "mesh_missing_file",               # the OBJ file itself
    "mesh_file_is_directory",
    "mesh_file_not_regular",
    "transform_overflows",              # composite of valid steps
    "transform_underflows",
    "transform_scale_too_large",        # the composite's scale factors, which the renderer inverts
    "transform_scale_too_small",
    "radius_too_large_as_scaled",       # a radius within its limit, times its transform's scale
    "mesh_obj_index_out_of_range",
    "mesh_obj_no_faces",
    "mesh_obj_not_finite",
    "mesh_obj_parse_error",
    "mesh_obj_short_face",
    "mesh_file_unknown_extension",      # the file's extension names its format
    "mesh_key_on_ply",                  # "mesh" only with a glTF file
    "mesh_ply_no_faces",                # the mesh files themselves
    "mesh_stl_truncated",
    "mesh_stl_empty",
    "mesh_gltf_lines",
    "mesh_gltf_unknown_mesh",
    "mesh_gltf_mesh_index_out_of_range",  # the glTF file's meshes and primitives
    "mesh_gltf_primitive_out_of_range",
}


class NotJson(Exception):
    pass


def _reject_constant(name):
    raise NotJson(f"non-standard constant {name}")


def _float(text):
    value = float(text)
    if math.isinf(value):
        raise NotJson(f"number {text} overflows a double")
    return value


def load(path):
    """The document, or raises NotJson for text the loader rejects as a syntax error."""
    try:
        return json.loads(path.read_text(encoding="utf-8"), parse_constant=_reject_constant,
                          parse_float=_float)
    except (ValueError, UnicodeDecodeError) as error:
        raise NotJson(str(error)) from error


def first_error(validator, document):
    error = jsonschema.exceptions.best_match(validator.iter_errors(document))
    if error is None:
        return None
    pointer = "".join(f"/{part}" for part in error.absolute_path)
    return f"#{pointer}: {error.message}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--schema", required=True, type=pathlib.Path)
    parser.add_argument("--valid", nargs="+", default=[], type=pathlib.Path)
    parser.add_argument("--invalid", type=pathlib.Path)
    args = parser.parse_args()

    schema = json.loads(args.schema.read_text(encoding="utf-8"))
    Draft202012Validator.check_schema(schema)
    validator = Draft202012Validator(schema)
    failures = []
    counts = {"valid": 0, "rejected": 0, "loader-only": 0, "syntax": 0}

    for folder in args.valid:
        for path in sorted(folder.rglob("*.json")):
            if path.name.endswith(".schema.json"):
                continue
            try:
                problem = first_error(validator, load(path))
            except NotJson as error:
                problem = f"not JSON: {error}"
            if problem:
                failures.append(f"{path}: should validate, but {problem}")
            counts["valid"] += 1

    if args.invalid:
        seen = set()
        for path in sorted(args.invalid.glob("*.json")):
            name = path.stem
            seen.add(name)
            try:
                document = load(path)
            except NotJson:
                counts["syntax"] += 1  # a syntax error for the loader too; nothing to validate
                continue
            problem = first_error(validator, document)
            if name in LOADER_ONLY:
                counts["loader-only"] += 1
                if problem:
                    failures.append(f"{path}: listed in LOADER_ONLY but the schema rejects it "
                                    f"({problem}); remove it from the list")
            else:
                counts["rejected"] += 1
                if not problem:
                    failures.append(f"{path}: the loader rejects it but the schema accepts it; "
                                    "tighten the schema or add it to LOADER_ONLY")
        for name in sorted(LOADER_ONLY - seen):
            failures.append(f"LOADER_ONLY names {name}, which is not in {args.invalid}")
        if counts["rejected"] == 0:
            failures.append(f"no document in {args.invalid} was checked for rejection")

    if counts["valid"] == 0:
        failures.append("no valid scene was found to validate")
    for failure in failures:
        print(failure, file=sys.stderr)
    print(f"{counts['valid']} scenes validate; {counts['rejected']} invalid scenes rejected; "
          f"{counts['loader-only']} left to the loader; {counts['syntax']} not JSON")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
