#!/usr/bin/env python3
"""Writes the mesh fuzz target's seed (tests/fuzz/corpus/mesh/triangle.glb): a glTF 2.0
binary with one triangle mesh carrying POSITION, NORMAL, TEXCOORD_0 and uint16 indices,
the attributes load_package requires. Usage: tests/fuzz/mesh_seed.py OUT.glb"""
import json, struct, sys

pos = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
nrm = [0.0, 0.0, 1.0] * 3
uv = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
idx = [0, 1, 2]
blob = struct.pack("<9f", *pos) + struct.pack("<9f", *nrm) + struct.pack("<6f", *uv) + struct.pack("<3H", *idx)
blob += b"\0" * (-len(blob) % 4)
doc = {
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3}]}],
    "buffers": [{"byteLength": len(blob)}],
    "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 36},
        {"buffer": 0, "byteOffset": 36, "byteLength": 36},
        {"buffer": 0, "byteOffset": 72, "byteLength": 24},
        {"buffer": 0, "byteOffset": 96, "byteLength": 6},
    ],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
        {"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"},
    ],
}
js = json.dumps(doc, separators=(",", ":")).encode()
js += b" " * (-len(js) % 4)
body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(blob), b"BIN\0") + blob
with open(sys.argv[1], "wb") as f:
    f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
