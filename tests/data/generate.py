#!/usr/bin/env python3
"""Writes the test models in tests/data/models/ and the bad-input corpus in tests/data/bad/.

The files are committed; this script documents how each was made and rebuilds them
(`python3 tests/data/generate.py` from the repository root; standard library only).
What each bad file must produce is listed in tests/data/bad/expected.toml.
"""

import base64
import json
import math
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.abspath(__file__))
MODELS = os.path.join(ROOT, "models")
BAD = os.path.join(ROOT, "bad")
DAMAGED = os.path.join(ROOT, "damaged")


def png(width, height, rows):
    """RGB8 PNG from rows of (r, g, b) tuples."""
    raw = b"".join(b"\0" + bytes(c for px in row for c in px) for row in rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def png_header_only(width, height):
    """A PNG whose header claims width x height, with almost none of the pixel data."""
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    crc = struct.pack(">I", zlib.crc32(b"IHDR" + ihdr) & 0xFFFFFFFF)
    idat = zlib.compress(b"\0" * 64)
    idat_chunk = struct.pack(">I", len(idat)) + b"IDAT" + idat + struct.pack(">I", zlib.crc32(b"IDAT" + idat) & 0xFFFFFFFF)
    return b"\x89PNG\r\n\x1a\n" + struct.pack(">I", len(ihdr)) + b"IHDR" + ihdr + crc + idat_chunk


# Hull stripes, top row first: blue sheer line, white topsides, red bottom.
STRIPES = [(40, 60, 160)] * 2 + [(235, 235, 225)] * 4 + [(170, 30, 25)] * 10


def stripes_png():
    return png(4, len(STRIPES), [[c] * 4 for c in STRIPES])


class Builder:
    """Accumulates one binary buffer, its views and accessors."""

    def __init__(self):
        self.bin = bytearray()
        self.views = []
        self.accessors = []

    def view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            v["target"] = target
        self.bin += data
        self.views.append(v)
        return len(self.views) - 1

    def floats(self, items, kind):
        flat = [c for it in items for c in it]
        view = self.view(struct.pack("<%df" % len(flat), *flat), 34962)
        acc = {"bufferView": view, "componentType": 5126, "count": len(items), "type": kind}
        if kind == "VEC3":
            acc["min"] = [min(it[i] for it in items) for i in range(3)]
            acc["max"] = [max(it[i] for it in items) for i in range(3)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def indices(self, idx):
        view = self.view(struct.pack("<%dI" % len(idx), *idx), 34963)
        self.accessors.append({"bufferView": view, "componentType": 5125, "count": len(idx), "type": "SCALAR"})
        return len(self.accessors) - 1


def hull(stations=24, rows=8, length=4.0, beam=1.6, depth=0.8, sheer=0.35):
    """An open-topped pointed-bow hull surface (+X bow), keel at y = -depth, and its deck."""
    pos, uv, idx = [], [], []
    for side in (1, -1):
        base = len(pos)
        for i in range(stations + 1):
            u = i / stations
            x = (u - 0.5) * length
            half = 0.5 * beam * (1 - max(0.0, 2 * u - 1) ** 2.2) ** 0.6
            top = sheer * (0.6 + 0.4 * max(0.0, 2 * u - 1) ** 2)
            for j in range(rows + 1):
                a = j / rows * math.pi / 2
                y = -depth + (top + depth) * (1 - math.cos(a))
                pos.append((x, y, side * half * math.sin(a)))
                uv.append((u, 1 - j / rows))
        for i in range(stations):
            for j in range(rows):
                a, b = base + i * (rows + 1) + j, base + (i + 1) * (rows + 1) + j
                idx += [a, b, b + 1, a, b + 1, a + 1] if side > 0 else [a, b + 1, b, a, a + 1, b + 1]
    normals = smooth_normals(pos, idx)
    # Deck: a strip over the gunwale line closes the top, so no water shows inside.
    ring = [pos[i * (rows + 1) + rows] for i in range(stations + 1)]
    other = [pos[(stations + 1) * (rows + 1) + i * (rows + 1) + rows] for i in range(stations + 1)]
    deck_pos, deck_idx = ring + other, []
    n = stations + 1
    for i in range(stations):
        deck_idx += [i, i + 1, n + i + 1, i, n + i + 1, n + i]
    return pos, uv, normals, idx, deck_pos, deck_idx


def smooth_normals(pos, idx):
    acc = [[0.0, 0.0, 0.0] for _ in pos]
    for a, b, c in zip(idx[0::3], idx[1::3], idx[2::3]):
        e1 = [pos[b][k] - pos[a][k] for k in range(3)]
        e2 = [pos[c][k] - pos[a][k] for k in range(3)]
        n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
        for v in (a, b, c):
            acc[v] = [acc[v][k] + n[k] for k in range(3)]
    out = []
    for n in acc:
        length = math.sqrt(sum(c * c for c in n)) or 1.0
        out.append(tuple(c / length for c in n))
    return out


FACE_NORMALS = [(0, 0, 1), (0, 0, -1), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)]


def box(lo, hi):
    """Flat-faced box (24 vertices); its face normals are FACE_NORMALS, 4 vertices each."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    faces = [
        [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],
        [(x1, y0, z0), (x0, y0, z0), (x0, y1, z0), (x1, y1, z0)],
        [(x1, y0, z1), (x1, y0, z0), (x1, y1, z0), (x1, y1, z1)],
        [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)],
        [(x0, y1, z1), (x1, y1, z1), (x1, y1, z0), (x0, y1, z0)],
        [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],
    ]
    pos, idx = [], []
    for f in faces:
        b = len(pos)
        pos += f
        idx += [b, b + 1, b + 2, b, b + 2, b + 3]
    return pos, idx


def skiff(image_source):
    """A skiff: textured hull with normals, a deck and a mast without normals (generated flat
    by the loader), and a cabin with normals under a rotated, non-uniformly scaled node.
    Returns (json, bin)."""
    b = Builder()
    pos, uv, normals, idx, deck_pos, deck_idx = hull()
    hull_attr = {"POSITION": b.floats(pos, "VEC3"), "NORMAL": b.floats(normals, "VEC3"), "TEXCOORD_0": b.floats(uv, "VEC2")}
    hull_prim = {"attributes": hull_attr, "indices": b.indices(idx), "material": 0}
    deck_prim = {"attributes": {"POSITION": b.floats(deck_pos, "VEC3")}, "indices": b.indices(deck_idx), "material": 1}
    cab_pos, cab_idx = box((-0.5, 0.0, -0.5), (0.5, 1.0, 0.5))
    cab_normals = [n for n in FACE_NORMALS for _ in range(4)]
    cabin = {"attributes": {"POSITION": b.floats(cab_pos, "VEC3"), "NORMAL": b.floats(cab_normals, "VEC3")}, "indices": b.indices(cab_idx), "material": 2}
    mast_pos, mast_idx = box((-0.04, 0.0, -0.04), (0.04, 2.4, 0.04))
    mast = {"attributes": {"POSITION": b.floats(mast_pos, "VEC3")}, "indices": b.indices(mast_idx), "material": 3}
    image = {"mimeType": "image/png"}
    image.update(image_source(b))
    doc = {
        "asset": {"version": "2.0", "generator": "water-ssr tests/data/generate.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "skiff", "mesh": 0, "children": [1, 2]},
            # Cabin: 1.2 m long, 0.7 m tall, 0.9 m wide, a little aft, turned 90 degrees.
            {"name": "cabin", "mesh": 1, "translation": [-0.6, 0.2, 0.0], "rotation": [0, math.sin(math.pi / 4), 0, math.cos(math.pi / 4)], "scale": [0.9, 0.7, 1.2]},
            {"name": "mast", "mesh": 2, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 0.2, 0, 1]},
        ],
        "meshes": [{"name": "hull", "primitives": [hull_prim, deck_prim]}, {"name": "cabin", "primitives": [cabin]}, {"name": "mast", "primitives": [mast]}],
        "materials": [
            {"name": "hull", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
            {"name": "deck", "pbrMetallicRoughness": {"baseColorFactor": [0.45, 0.28, 0.12, 1]}},
            {"name": "cabin", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.75, 1]}},
            {"name": "mast", "pbrMetallicRoughness": {"baseColorFactor": [0.3, 0.2, 0.1, 1]}},
        ],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"wrapS": 33071, "wrapT": 33071}],
        "images": [image],
        "accessors": b.accessors,
        "bufferViews": b.views,
    }
    return doc, bytes(b.bin)


def glb(doc, binary):
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    out = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return b"glTF" + struct.pack("<II", 2, 12 + len(out)) + out


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)


def good_models():
    tex = stripes_png()
    # GLB: everything in the binary chunk, the image through a buffer view.
    doc, binary = skiff(lambda b: {"bufferView": b.view(tex)})
    doc["buffers"] = [{"byteLength": len(binary)}]
    write(os.path.join(MODELS, "skiff.glb"), glb(doc, binary))
    # .gltf with an external buffer and image.
    doc, binary = skiff(lambda b: {"uri": "skiff-stripes.png"})
    doc["buffers"] = [{"byteLength": len(binary), "uri": "skiff.bin"}]
    write(os.path.join(MODELS, "skiff.gltf"), json.dumps(doc, indent=1))
    write(os.path.join(MODELS, "skiff.bin"), binary)
    write(os.path.join(MODELS, "skiff-stripes.png"), tex)
    # .gltf with the buffer and image embedded as data URIs.
    doc, binary = skiff(lambda b: {"uri": "data:image/png;base64," + base64.b64encode(tex).decode()})
    doc["buffers"] = [{"byteLength": len(binary), "uri": "data:application/octet-stream;base64," + base64.b64encode(binary).decode()}]
    write(os.path.join(MODELS, "skiff-embedded.gltf"), json.dumps(doc))
    obj_models(tex)


def obj_models(tex):
    """The same hull as OBJ (Z up, in centimetres, as CAD exports often are) with an MTL."""
    pos, uv, _, idx, deck_pos, deck_idx = hull()
    cm = lambda p: (100 * p[0], -100 * p[2], 100 * p[1])  # Y-up metres to Z-up centimetres
    lines = ["# dinghy: Z-up, centimetres; written by tests/data/generate.py", "mtllib dinghy.mtl", "o hull", "usemtl hull"]
    lines += ["v %.4f %.4f %.4f" % cm(p) for p in pos]
    # OBJ textures repeat, so the edge rows would blend with the opposite edge: the v
    # coordinates run between the centres of the first and last texel rows instead.
    rows = len(STRIPES)
    lines += ["vt %.6f %.6f" % (t[0], 1 - (0.5 + (rows - 1) * t[1]) / rows) for t in uv]
    lines += ["f %d/%d %d/%d %d/%d" % (a + 1, a + 1, b + 1, b + 1, c + 1, c + 1) for a, b, c in zip(idx[0::3], idx[1::3], idx[2::3])]
    base = len(pos)
    lines += ["o deck", "usemtl deck"] + ["v %.4f %.4f %.4f" % cm(p) for p in deck_pos]
    lines += ["f %d %d %d" % (base + a + 1, base + b + 1, base + c + 1) for a, b, c in zip(deck_idx[0::3], deck_idx[1::3], deck_idx[2::3])]
    write(os.path.join(MODELS, "dinghy.obj"), "\n".join(lines) + "\n")
    write(os.path.join(MODELS, "dinghy.mtl"), "newmtl hull\nKd 1 1 1\nmap_Kd skiff-stripes.png\n\nnewmtl deck\nKd 0.45 0.28 0.12\n")
    # The same OBJ naming an MTL that is not there: loads grey, with a warning.
    write(os.path.join(MODELS, "dinghy-no-mtl.obj"), "\n".join(lines).replace("mtllib dinghy.mtl", "mtllib missing.mtl") + "\n")


def open_hull():
    """An open boat: the skiff's hull with a transom and no deck, a thwart and a mast, all
    without normals (so the loader splits every triangle into vertices of its own and the
    automatic water clip must weld them to find the rim). Returns (json, bin)."""
    stations, rows = 24, 8
    pos, _, _, idx, _, _ = hull(stations, rows)
    # Transom: a fan from the middle of its top edge over the stern section (station 0 of
    # both sides, keel to gunwale), so the only opening is the rim.
    section = [pos[j] for j in range(rows, -1, -1)] + [pos[(stations + 1) * (rows + 1) + j] for j in range(1, rows + 1)]
    top = section[0][1]
    centre = len(pos)
    pos.append((section[0][0], top, 0.0))
    first = len(pos)
    pos += section
    for k in range(len(section) - 1):
        idx += [centre, first + k, first + k + 1]
    b = Builder()
    hull_prim = {"attributes": {"POSITION": b.floats(pos, "VEC3")}, "indices": b.indices(idx), "material": 0}
    thwart_pos, thwart_idx = box((-0.2, -0.1, -0.5), (0.2, -0.02, 0.5))
    thwart = {"attributes": {"POSITION": b.floats(thwart_pos, "VEC3")}, "indices": b.indices(thwart_idx), "material": 1}
    # The mast stands on the thwart and rises through the rim's plane: its own loop in the
    # cross-section, inside the hull's, is not capped.
    mast_pos, mast_idx = box((-0.03, -0.02, -0.03), (0.03, 1.8, 0.03))
    mast = {"attributes": {"POSITION": b.floats(mast_pos, "VEC3")}, "indices": b.indices(mast_idx), "material": 1}
    doc = {
        "asset": {"version": "2.0", "generator": "water-ssr tests/data/generate.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "open-hull", "mesh": 0}],
        "meshes": [{"name": "open-hull", "primitives": [hull_prim, thwart, mast]}],
        "materials": [
            {"name": "hull", "pbrMetallicRoughness": {"baseColorFactor": [0.55, 0.12, 0.08, 1]}},
            {"name": "wood", "pbrMetallicRoughness": {"baseColorFactor": [0.45, 0.28, 0.12, 1]}},
        ],
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{"byteLength": len(b.bin)}],
    }
    return doc, bytes(b.bin)


def open_models():
    """The open hull (GLB), and a hand-made cap for it in the model's own units (OBJ, Y up):
    the rim's outline at the rim's lowest height, for `clip = "open-hull-cap.obj"`."""
    doc, binary = open_hull()
    write(os.path.join(MODELS, "open-hull.glb"), glb(doc, binary))
    stations, rows = 24, 8
    pos = hull(stations, rows)[0]
    ring = [pos[i * (rows + 1) + rows] for i in range(stations + 1)]
    ring += [pos[(stations + 1) * (rows + 1) + i * (rows + 1) + rows] for i in range(stations, -1, -1)]
    low = min(p[1] for p in ring)
    lines = ["# The open hull's water clip, model units (Y up): written by tests/data/generate.py"]
    lines += ["v %.6f %.6f %.6f" % (p[0], low, p[2]) for p in ring]
    lines += ["f " + " ".join(str(i + 1) for i in range(len(ring)))]
    write(os.path.join(MODELS, "open-hull-cap.obj"), "\n".join(lines) + "\n")


def damaged_models():
    """Models whose texture image is missing or cannot be decoded: each loads with a warning,
    the part drawn with its colour factor alone."""
    corrupt = stripes_png()[:60]
    factor = {"baseColorFactor": [0.5, 0.25, 1.0, 1]}
    # Two primitives use the broken image: it is warned about once.
    doc = textured_triangle("data:image/png;base64," + base64.b64encode(corrupt).decode(), factor)
    doc["meshes"][0]["primitives"].append(dict(doc["meshes"][0]["primitives"][0]))
    write(os.path.join(DAMAGED, "corrupt-texture.gltf"), json.dumps(doc))
    write(os.path.join(DAMAGED, "missing-texture.gltf"), json.dumps(textured_triangle("no-such-image.png", factor)))
    obj_tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
    write(os.path.join(DAMAGED, "corrupt-texture.obj"), "mtllib corrupt-texture.mtl\n" + obj_tri + "usemtl broken\nf 1/1 2/2 3/3\n")
    write(os.path.join(DAMAGED, "corrupt-texture.mtl"), "newmtl broken\nKd 0.5 0.25 1\nmap_Kd corrupt-texture.png\n")
    write(os.path.join(DAMAGED, "corrupt-texture.png"), corrupt)


def triangle_gltf(positions, indices=None, extra=None, index_count=None):
    """A one-primitive glTF with embedded buffer; `extra` is merged into the document."""
    b = Builder()
    prim = {"attributes": {"POSITION": b.floats(positions, "VEC3")}}
    if indices is not None:
        prim["indices"] = b.indices(indices)
        if index_count is not None:
            b.accessors[prim["indices"]]["count"] = index_count
    doc = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [prim]}],
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{"byteLength": len(b.bin), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(b.bin)).decode()}],
    }
    for k, v in (extra or {}).items():
        doc[k] = v
    return doc


TRI = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]


def bad_corpus():
    good_glb = open(os.path.join(MODELS, "skiff.glb"), "rb").read()
    files = {
        "truncated.glb": good_glb[: len(good_glb) // 2],
        "header-only.glb": good_glb[:20],
        "corrupt.gltf": '{"asset": {"version": "2.0"}, "meshes": [ {"primitives": [}',
        "not-gltf.glb": b"PK\x03\x04 this is a zip file, not a GLB" + bytes(range(256)),
        "no-asset.gltf": json.dumps({"meshes": []}),
        "draco.gltf": json.dumps(triangle_gltf(TRI, extra={"extensionsUsed": ["KHR_draco_mesh_compression"], "extensionsRequired": ["KHR_draco_mesh_compression"]})),
        "meshopt.glb": glb({"asset": {"version": "2.0"}, "extensionsUsed": ["EXT_meshopt_compression"], "extensionsRequired": ["EXT_meshopt_compression"]}, b""),
        "empty-scene.gltf": json.dumps({"asset": {"version": "2.0"}, "scenes": [{"nodes": []}]}),
        "points-only.gltf": json.dumps(triangle_gltf(TRI, extra={})).replace('"primitives": [{', '"primitives": [{"mode": 0, '),
        "indices-out-of-range.gltf": json.dumps(triangle_gltf(TRI, [0, 1, 7])),
    }
    # NaN and infinity cannot be written in JSON: they go in the binary buffer.
    b = Builder()
    b.floats([(0, 0, 0), (1, 0, 0), (0, float("inf"), 0)], "VEC3")
    inf_doc = {"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
               "accessors": [{k: v for k, v in b.accessors[0].items() if k not in ("min", "max")}], "bufferViews": b.views, "buffers": [{"byteLength": len(b.bin)}]}
    files["inf-vertex.glb"] = glb(inf_doc, bytes(b.bin))
    files["nan-vertex.gltf"] = json.dumps(nan_free(triangle_gltf([(0, 0, 0), (float("nan"), 0, 0), (0, 1, 0)])))

    d = triangle_gltf(TRI)
    d["buffers"] = [{"byteLength": 36, "uri": "no-such-buffer.bin"}]
    files["missing-buffer.gltf"] = json.dumps(d)
    d = triangle_gltf(TRI)
    d["buffers"][0]["byteLength"] = 4000
    files["truncated-buffer.gltf"] = json.dumps(d)
    d = triangle_gltf(TRI)
    d["accessors"][0]["count"] = 300
    files["accessor-past-view.gltf"] = json.dumps(nan_free(d))
    d = triangle_gltf(TRI)
    d["bufferViews"][0]["byteStride"] = 4
    files["bad-stride.gltf"] = json.dumps(nan_free(d))
    d = triangle_gltf(TRI)
    d["accessors"][0]["type"] = "VEC2"
    files["wrong-type.gltf"] = json.dumps(nan_free(d))
    d = triangle_gltf(TRI)
    d["nodes"] = [{"children": [1]}, {"children": [2], "mesh": 0}, {"children": [1]}]
    files["node-cycle.gltf"] = json.dumps(nan_free(d))
    d = triangle_gltf(TRI)
    d["buffers"][0]["uri"] = "http://example.invalid/boat.bin"
    files["http-buffer.gltf"] = json.dumps(nan_free(d))
    # 3 million triangles declared over a buffer that does not exist: refused before reading.
    d = triangle_gltf(TRI, [0, 1, 2], index_count=9_000_000)
    d["buffers"] = [{"byteLength": 48, "uri": "this-buffer-is-never-read.bin"}]
    files["too-many-triangles.gltf"] = json.dumps(nan_free(d))
    files["huge-texture.gltf"] = json.dumps(textured_triangle("data:image/png;base64," + base64.b64encode(png_header_only(100_000, 100_000)).decode()))

    obj_tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
    files.update({
        "corrupt.obj": "v 0 0 0\nv 1 0 zero\nv 0 1 0\nf 1 2 3\n",
        "truncated.obj": obj_tri + "f 1/",
        "indices-out-of-range.obj": obj_tri + "vn 0 0 1\nf 1//1 2//1 9//1\n",
        "nan-vertex.obj": "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
        "inf-vertex.obj": "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n",
        "empty.obj": "# nothing but a comment\nv 0 0 0\n",
        "binary.obj": b"v 0 0 0\n\xff\xfe\x00garbage\n",
        "huge-texture.obj": "mtllib huge-texture.mtl\n" + obj_tri + "vt 0 0\nvt 1 0\nvt 0 1\nusemtl huge\nf 1/1 2/2 3/3\n",
        "huge-texture.mtl": "newmtl huge\nKd 1 1 1\nmap_Kd huge-texture.png\n",
        "huge-texture.png": png_header_only(100_000, 100_000),
        "boat.fbx": b"Kaydara FBX Binary  \x00",
        "directory.glb/README": "A directory named like a model: reading it fails.\n",
    })
    scenes = {
        "type-error.toml": "[sun]\nelevation_deg = 30\nintensity = \"bright\"\n",
        "unknown-key.toml": "[sun]\ncolour = [1.0, 0.9, 0.8]\n",
        "unknown-table.toml": "[sun]\nintensity = 1.2\n\n[fog]\ndensity = 0.1\n",
        "syntax-error.toml": "[water\nreflectivity = 0.5\n",
        "out-of-range.toml": "[sun]\nazimuth_deg = 10\nelevation_deg = 120\n",
        "wrong-length.toml": "[sky]\nzenith = [0.1, 0.2]\n",
        "negative-steps.toml": "[ssr]\nmax_steps = -5\n",
        "nan-value.toml": "[water]\nreflectivity = nan\n",
        "too-many-waves.toml": "".join("[[water.waves]]\namplitude = 0.01\nwavelength = %d\n\n" % (i + 2) for i in range(9)),
        "bad-wave.toml": "[[water.waves]]\namplitude = 0.1\n\n[[water.waves]]\nwavelength = -3\n",
        "bad-up.toml": "[model]\npath = \"../models/skiff.glb\"\nup = \"x\"\n",
        "bad-scale.toml": "[model]\npath = \"../models/skiff.glb\"\nscale = 0\n",
        "model-missing.toml": "[model]\npath = \"no-such-boat.glb\"\n",
        "model-bad.toml": "[model]\npath = \"truncated.glb\"\n",
        "clip-bad.toml": "[model]\npath = \"../models/open-hull.glb\"\nclip = \"cap.fbx\"\n",
        "clip-missing.toml": "[model]\npath = \"../models/open-hull.glb\"\nclip = \"no-such-cap.obj\"\n",
        "clip-corrupt.toml": "[model]\npath = \"../models/open-hull.glb\"\nclip = \"corrupt.obj\"\n",
        "binary.toml": b"\x00\xff\xfe[sun]\n",
    }
    files.update(scenes)
    for name, data in files.items():
        write(os.path.join(BAD, name), data)


def nan_free(doc):
    """Drops accessor min/max, which JSON cannot hold when they are NaN."""
    for a in doc.get("accessors", []):
        a.pop("min", None)
        a.pop("max", None)
    return doc


def textured_triangle(image_uri, factors=None):
    b = Builder()
    doc = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": b.floats(TRI, "VEC3"), "TEXCOORD_0": b.floats([(0, 0), (1, 0), (0, 1)], "VEC2")}, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": dict({"baseColorTexture": {"index": 0}}, **(factors or {}))}],
        "textures": [{"source": 0}],
        "images": [{"uri": image_uri}],
        "accessors": b.accessors,
        "bufferViews": b.views,
    }
    doc["buffers"] = [{"byteLength": len(b.bin), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(b.bin)).decode()}]
    return doc


if __name__ == "__main__":
    good_models()
    open_models()
    damaged_models()
    bad_corpus()
