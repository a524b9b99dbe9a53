#!/usr/bin/env python3
"""Converts an OBJ of triangles ("v", "vn", "f a//a b//b c//c" as bench/make_scenes.py writes them)
into binary PLY (little endian, x y z nx ny nz float32, one list per face), binary STL and
glTF binary (.glb: POSITION, NORMAL, uint32 indices), for the mesh-format load benchmark
(docs/benchmarks.md, "Mesh formats"). Usage: convert_mesh.py IN.obj OUT_STEM
"""
import json
import struct
import sys


def read_obj(path):
    v, n, faces = [], [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                v.append(tuple(map(float, line.split()[1:4])))
            elif line.startswith("vn "):
                n.append(tuple(map(float, line.split()[1:4])))
            elif line.startswith("f "):
                faces.append(tuple(int(c.split("/")[0]) - 1 for c in line.split()[1:4]))
    return v, n, faces


def main():
    src, stem = sys.argv[1], sys.argv[2]
    v, n, faces = read_obj(src)
    with open(stem + ".ply", "wb") as out:
        out.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(v)}\n"
                   "property float x\nproperty float y\nproperty float z\n"
                   "property float nx\nproperty float ny\nproperty float nz\n"
                   f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n").encode())
        pack = struct.Struct("<6f").pack
        out.write(b"".join(pack(*p, *q) for p, q in zip(v, n)))
        pack = struct.Struct("<B3i").pack
        out.write(b"".join(pack(3, *f) for f in faces))
    with open(stem + ".stl", "wb") as out:
        out.write(b"binary STL from bench/convert_mesh.py".ljust(80, b" "))
        out.write(struct.pack("<I", len(faces)))
        pack = struct.Struct("<12fH").pack
        out.write(b"".join(pack(0, 0, 0, *v[a], *v[b], *v[c], 0) for a, b, c in faces))
    pos = b"".join(struct.pack("<3f", *p) for p in v)
    nor = b"".join(struct.pack("<3f", *q) for q in n)
    idx = b"".join(struct.pack("<3I", *f) for f in faces)
    binary = pos + nor + idx
    lo = [min(p[k] for p in v) for k in range(3)]
    hi = [max(p[k] for p in v) for k in range(3)]
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"name": "icosphere", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
           "buffers": [{"byteLength": len(binary)}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                           {"buffer": 0, "byteOffset": len(pos), "byteLength": len(nor)},
                           {"buffer": 0, "byteOffset": len(pos) + len(nor), "byteLength": len(idx)}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(v), "type": "VEC3", "min": lo, "max": hi},
                         {"bufferView": 1, "componentType": 5126, "count": len(v), "type": "VEC3"},
                         {"bufferView": 2, "componentType": 5125, "count": 3 * len(faces), "type": "SCALAR"}]}
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    with open(stem + ".glb", "wb") as out:
        out.write(struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(js) + 8 + len(binary)))
        out.write(struct.pack("<I4s", len(js), b"JSON") + js)
        out.write(struct.pack("<I4s", len(binary), b"BIN\0") + binary)


if __name__ == "__main__":
    main()
