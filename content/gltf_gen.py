#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Geometry and glTF writing shared by the generators of slfkit's bundled content
(content/*/make_*.py): small vector helpers, lightmap chart packing, quads, boxes, UV spheres,
tori and disks with a second, area-proportional UV set (TEXCOORD_1) for the texel placement, the
self-checks every primitive passes, and a writer of one .bin with its accessors.

Standard library only. Deterministic: the same calls give byte-identical files.
"""

import json
import math
import os
import struct
import sys

# Lightmap (TEXCOORD_1) gutter around and between charts, in UV units: two texels at 64x64,
# matching the placement's default of two dilation rings.
GUTTER = 2.0 / 64.0


# ---------------------------------------------------------------------------------------------
# Small vector helpers


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a):
    n = math.sqrt(dot(a, a))
    return (a[0] / n, a[1] / n, a[2] / n)


def r6(x):
    """Rounds to 6 decimals so that the JSON and the binary do not depend on float noise."""
    v = round(x, 6)
    return 0.0 if v == 0.0 else v


# ---------------------------------------------------------------------------------------------
# Geometry. Every builder returns a dict of lists: pos, nrm, uv0, uv1 (per vertex) and tri
# (index triples, counter-clockwise seen from the side the normals point to).


def new_geom():
    return {"pos": [], "nrm": [], "uv0": [], "uv1": [], "tri": []}


def pack_rects(sizes, gutter=GUTTER):
    """Shelf-packs rectangles (w, h) in metres into [0, 1]^2 at one common scale (uniform
    texel density), with `gutter` around and between them. Returns [(x0, y0, s)] per rect:
    the chart's UV origin and UV units per metre."""

    def place(s):
        out, x, y, row_h = [], gutter, gutter, 0.0
        for w, h in sizes:
            w, h = w * s, h * s
            if x + w + gutter > 1.0 + 1e-12:  # new shelf
                x, y, row_h = gutter, y + row_h + gutter, 0.0
            if x + w + gutter > 1.0 + 1e-12 or y + h + gutter > 1.0 + 1e-12:
                return None
            out.append((x, y, s))
            x += w + gutter
            row_h = max(row_h, h)
        return out

    lo, hi = 0.0, 1.0 / max(max(w, h) for w, h in sizes)
    for _ in range(60):  # bisection on the scale
        mid = 0.5 * (lo + hi)
        if place(mid) is None:
            hi = mid
        else:
            lo = mid
    return place(lo)


def add_quads(g, quads):
    """quads: list of (corner, edge_u, edge_v) with the normal cross(edge_u, edge_v). Each quad is
    its own lightmap chart (packed at a common scale); TEXCOORD_0 spans [0, 1] per quad."""
    sizes = [(math.sqrt(dot(eu, eu)), math.sqrt(dot(ev, ev))) for _, eu, ev in quads]
    charts = pack_rects(sizes)
    for (c, eu, ev), (w, h), (x0, y0, s) in zip(quads, sizes, charts):
        n = normalize(cross(eu, ev))
        base = len(g["pos"])
        for a, b in ((0, 0), (1, 0), (1, 1), (0, 1)):
            g["pos"].append(add(c, add(scale(eu, a), scale(ev, b))))
            g["nrm"].append(n)
            g["uv0"].append((a, 1 - b))  # glTF UV origin is the image's top-left
            g["uv1"].append((x0 + a * w * s, y0 + b * h * s))
        g["tri"] += [(base, base + 1, base + 2), (base, base + 2, base + 3)]



def box(sx, sy, sz):
    """Axis-aligned box centred at the origin, 24 vertices, flat normals, six lightmap charts."""
    hx, hy, hz = sx / 2, sy / 2, sz / 2
    quads = [
        ((-hx, -hy, hz), (sx, 0, 0), (0, sy, 0)),     # +Z
        ((hx, -hy, -hz), (-sx, 0, 0), (0, sy, 0)),    # -Z
        ((hx, -hy, hz), (0, 0, -sz), (0, sy, 0)),     # +X
        ((-hx, -hy, -hz), (0, 0, sz), (0, sy, 0)),    # -X
        ((-hx, hy, hz), (sx, 0, 0), (0, 0, -sz)),     # +Y
        ((-hx, -hy, -hz), (sx, 0, 0), (0, 0, sz)),    # -Y
    ]
    g = new_geom()
    add_quads(g, quads)
    return g


def quad_down(sx, sz):
    """A horizontal quad centred at the origin facing -Y (the ceiling light)."""
    g = new_geom()
    add_quads(g, [((-sx / 2, 0, -sz / 2), (sx, 0, 0), (0, 0, sz))])
    return g


def inset(u, v):
    """Maps [0, 1]^2 into the single-chart lightmap [GUTTER, 1 - GUTTER]^2."""
    k = 1.0 - 2.0 * GUTTER
    return (GUTTER + k * u, GUTTER + k * v)


def sphere(radius, seg, rings):
    """UV sphere, smooth normals. TEXCOORD_0: latitude-longitude (u = longitude, v = polar
    angle / pi). TEXCOORD_1: the same chart in Lambert's cylindrical equal-area projection
    (v = (1 - cos theta) / 2) so texels cover equal surface areas, inset by the gutter. Each
    pole triangle has its own pole vertex (at the middle of its segment), so no two triangles
    overlap in either UV set; the seam at longitude 0 duplicates its vertices."""
    g = new_geom()

    def vert(theta, phi, u):
        st, ct = math.sin(theta), math.cos(theta)
        n = (st * math.sin(phi), ct, st * math.cos(phi))
        g["pos"].append(scale(n, radius))
        g["nrm"].append(n)
        g["uv0"].append((u, theta / math.pi))
        g["uv1"].append(inset(u, (1.0 - ct) / 2.0))
        return len(g["pos"]) - 1

    ring_index = []  # ring r = 1 .. rings-1, seg+1 vertices each
    for r in range(1, rings):
        theta = math.pi * r / rings
        ring_index.append([vert(theta, 2 * math.pi * i / seg, i / seg) for i in range(seg + 1)])
    top = [vert(0.0, 2 * math.pi * (i + 0.5) / seg, (i + 0.5) / seg) for i in range(seg)]
    bottom = [vert(math.pi, 2 * math.pi * (i + 0.5) / seg, (i + 0.5) / seg) for i in range(seg)]

    for i in range(seg):
        a, b = ring_index[0][i], ring_index[0][i + 1]
        g["tri"].append((top[i], a, b))
        for r in range(rings - 2):
            a, b = ring_index[r][i], ring_index[r][i + 1]
            c, d = ring_index[r + 1][i], ring_index[r + 1][i + 1]
            g["tri"] += [(a, c, d), (a, d, b)]
        a, b = ring_index[-1][i], ring_index[-1][i + 1]
        g["tri"].append((bottom[i], b, a))
    return g


def torus(major, minor, seg, sides, height=None):
    """Torus around +Y, smooth normals; the tube's cross-section is an ellipse with radius
    `minor` across and `height` / 2 (default `minor`) along Y, so a tall tube makes a bangle
    whose inner wall focuses light like a cylinder. TEXCOORD_0: u around the major circle, v
    around the tube. TEXCOORD_1: the same chart with v proportional to the surface area swept
    so far (for a circular tube (R phi + a sin phi) / (2 pi R), phi = 0 at the outer equator;
    integrated numerically for an elliptical one), inset by the gutter."""
    b = minor if height is None else height / 2.0

    def swept(phi, steps=256):  # integral of (R + a cos t) * |d(a cos t, b sin t)/dt| dt
        h, acc = phi / steps, 0.0
        for k in range(steps):
            t = (k + 0.5) * h
            acc += (major + minor * math.cos(t)) * math.hypot(minor * math.sin(t), b * math.cos(t)) * h
        return acc

    total = swept(2 * math.pi)
    g = new_geom()
    idx = []
    for j in range(sides + 1):
        phi = 2 * math.pi * j / sides
        cp, sp = math.cos(phi), math.sin(phi)
        v_area = 0.0 if j == 0 else 1.0 if j == sides else swept(phi) / total
        row = []
        for i in range(seg + 1):
            th = 2 * math.pi * i / seg
            ct, st = math.cos(th), math.sin(th)
            n = normalize((b * cp * st, minor * sp, b * cp * ct))
            p = ((major + minor * cp) * st, b * sp, (major + minor * cp) * ct)
            g["pos"].append(p)
            g["nrm"].append(n)
            g["uv0"].append((i / seg, j / sides))
            g["uv1"].append(inset(i / seg, v_area))
            row.append(len(g["pos"]) - 1)
        idx.append(row)
    for j in range(sides):
        for i in range(seg):
            a, b = idx[j][i], idx[j][i + 1]
            c, d = idx[j + 1][i], idx[j + 1][i + 1]
            g["tri"] += [(a, b, d), (a, d, c)]
    return g


def disk(radius, seg, rings, facing=-1):
    """Flat disk of `radius` in the XZ plane centred at the origin, normal `facing` * Y (-1: facing
    down, an area light over a scene; +1: facing up), made of a fan of `seg` triangles around one
    centre vertex and `rings` - 1 further rings of 2 * seg triangles at equal radius steps.
    TEXCOORD_0: the planar map (u, v) = (0.5 + x / 2r, 0.5 + z / 2r) of the disk's bounding
    square. TEXCOORD_1: the same map inset by the gutter, one round chart (area-proportional, as
    the surface is flat; it covers pi / 4 of the chart's square)."""
    assert facing in (-1, 1)
    g = new_geom()
    n = (0.0, float(facing), 0.0)

    def vert(x, z):
        u, v = 0.5 + x / (2 * radius), 0.5 + z / (2 * radius)
        g["pos"].append((x, 0.0, z))
        g["nrm"].append(n)
        g["uv0"].append((u, v))
        g["uv1"].append(inset(u, v))
        return len(g["pos"]) - 1

    def tri(a, b, c):  # (centre side, phi_i, phi_i+1): winds about -Y as phi goes from x to z
        g["tri"].append((a, b, c) if facing < 0 else (a, c, b))

    centre = vert(0.0, 0.0)
    ring_index = []
    for r in range(1, rings + 1):
        rr = radius * r / rings
        ring_index.append([vert(rr * math.cos(2 * math.pi * i / seg), rr * math.sin(2 * math.pi * i / seg))
                           for i in range(seg)])
    for i in range(seg):
        j = (i + 1) % seg
        tri(centre, ring_index[0][i], ring_index[0][j])
        for r in range(rings - 1):
            a, b = ring_index[r][i], ring_index[r][j]
            c, d = ring_index[r + 1][i], ring_index[r + 1][j]
            tri(a, c, d)
            tri(a, d, b)
    return g


def check(g, name):
    """Self-checks: every triangle's winding agrees with its vertex normals, UVs lie in [0, 1],
    TEXCOORD_1 triangles have positive area with one orientation (a flipped triangle would be
    a fold, i.e. an overlap) and their total area is below 1."""
    area1 = 0.0
    sign = None
    for t in g["tri"]:
        p0, p1, p2 = (g["pos"][i] for i in t)
        gn = cross(sub(p1, p0), sub(p2, p0))
        sn = add(add(g["nrm"][t[0]], g["nrm"][t[1]]), g["nrm"][t[2]])
        assert dot(gn, sn) > 0, f"{name}: triangle {t} winds against its normals"
        (u0, v0), (u1, v1), (u2, v2) = (g["uv1"][i] for i in t)
        a = 0.5 * ((u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0))
        assert abs(a) > 1e-9, f"{name}: degenerate TEXCOORD_1 triangle {t}"
        s = a > 0
        assert sign is None or s == sign, f"{name}: TEXCOORD_1 triangle {t} is folded over"
        sign = s
        area1 += abs(a)
    for key in ("uv0", "uv1"):
        for u, v in g[key]:
            assert 0.0 <= u <= 1.0 and 0.0 <= v <= 1.0, f"{name}: {key} ({u}, {v}) outside [0, 1]"
    assert area1 < 1.0, f"{name}: TEXCOORD_1 area {area1} exceeds the unit square"


# ---------------------------------------------------------------------------------------------
# glTF writer


class Writer:
    def __init__(self):
        self.bin = bytearray()
        self.views = []
        self.accessors = []

    def _view(self, data, target, name):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.views.append({"name": name, "buffer": 0, "byteOffset": len(self.bin),
                           "byteLength": len(data), "target": target})
        self.bin += data
        return len(self.views) - 1

    def vec(self, rows, kind, name, bounds=False):
        rows = [tuple(r6(x) for x in row) for row in rows]
        n = len(rows[0])
        data = b"".join(struct.pack("<%df" % n, *row) for row in rows)
        acc = {"name": name, "bufferView": self._view(data, 34962, name), "componentType": 5126,
               "count": len(rows), "type": kind}
        if bounds:
            acc["min"] = [min(r[k] for r in rows) for k in range(n)]
            acc["max"] = [max(r[k] for r in rows) for k in range(n)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def indices(self, tris, name):
        flat = [i for t in tris for i in t]
        assert max(flat) < 65536
        data = struct.pack("<%dH" % len(flat), *flat)
        self.accessors.append({"name": name, "bufferView": self._view(data, 34963, name),
                               "componentType": 5123, "count": len(flat), "type": "SCALAR"})
        return len(self.accessors) - 1

    def primitive(self, g, name, material):
        check(g, name)
        return {
            "attributes": {
                "POSITION": self.vec(g["pos"], "VEC3", name + ".POSITION", bounds=True),
                "NORMAL": self.vec(g["nrm"], "VEC3", name + ".NORMAL"),
                "TEXCOORD_0": self.vec(g["uv0"], "VEC2", name + ".TEXCOORD_0"),
                "TEXCOORD_1": self.vec(g["uv1"], "VEC2", name + ".TEXCOORD_1"),
            },
            "indices": self.indices(g["tri"], name + ".indices"),
            "material": material,
            "mode": 4,
        }


def quat_y(degrees):
    h = math.radians(degrees) / 2
    return [0.0, r6(math.sin(h)), 0.0, r6(math.cos(h))]


def pbr(name, base, metallic, roughness, **extra):
    m = {"name": name,
         "pbrMetallicRoughness": {"baseColorFactor": list(base) + [1.0],
                                  "metallicFactor": metallic, "roughnessFactor": roughness}}
    m.update(extra)
    return m



def write(out, name, gltf, data, meshes):
    """Writes <out>/<name>.gltf (and the .bin, when `data` is given) and prints triangle counts."""
    if data is not None:
        with open(os.path.join(out, name + ".bin"), "wb") as f:
            f.write(data)
    with open(os.path.join(out, name + ".gltf"), "w", encoding="utf-8", newline="\n") as f:
        json.dump(gltf, f, indent=1, sort_keys=False)
        f.write("\n")
    total = 0
    for m in meshes:
        n = sum(gltf["accessors"][p["indices"]]["count"] // 3 for p in m["primitives"])
        total += n
        print(f"{name}: {m['name']}: {n} triangles")
    print(f"{name}: total: {total} triangles" + ("" if data is None else f", {len(data)} bytes of buffer"))


def floor_quad(size):
    """A square of `size` metres at y = 0 centred on the origin, normal +Y: a ground plane."""
    g = new_geom()
    h = size / 2
    add_quads(g, [((-h, 0.0, h), (size, 0.0, 0.0), (0.0, 0.0, -size))])
    return g


def sphere_light(name, centre, radius, radiance):
    """A KHR_lights_punctual point light with extras.radius r, which slfkit imports as a small
    sphere of uniform radiance color * intensity / (pi r^2) (docs/import.md): intensity is the
    peak of the linear RGB `radiance` times pi r^2, color the radiance over that peak. `centre`
    is the caller's to put on the light's node."""
    peak = max(radiance)
    color = [r6(c / peak) for c in radiance]
    return {"name": name, "type": "point", "color": color, "intensity": r6(peak * math.pi * radius * radius),
            "extras": {"radius": radius}}


def light_nodes(lights):
    """One node per light of `lights` ((name, centre, radius, radiance) tuples, sphere_light's
    arguments), light i of the KHR_lights_punctual list on node i of the result."""
    return [{"name": name, "translation": list(centre), "extensions": {"KHR_lights_punctual": {"light": i}}}
            for i, (name, centre, _, _) in enumerate(lights)]


def camera_node(position, look_at=(0.0, 0.0, 0.0)):
    """The scenes' camera node (camera 0) at `position` in the x = 0 plane, turned about +X so
    that it looks down at `look_at` from the front."""
    half = math.atan2(position[1] - look_at[1], position[2] - look_at[2]) / 2
    return {"name": "Camera", "camera": 0, "translation": list(position),
            "rotation": [r6(-math.sin(half)), 0.0, 0.0, r6(math.cos(half))]}


def front_camera(yfov_degrees=40.0):
    """The scenes' perspective camera: 4:3, `yfov_degrees` vertical."""
    return {"name": "FrontView", "type": "perspective",
            "perspective": {"yfov": r6(math.radians(yfov_degrees)), "aspectRatio": r6(4.0 / 3.0),
                            "znear": 0.05, "zfar": 100.0}}


def document(w, content, script, scene, nodes, meshes, materials, lights, bin_name,
             extensions_used=("KHR_lights_punctual",), asset_extras=None):
    """The glTF document of a content scene: CC0 asset info naming the generator `script` of
    content/`content`, one scene `scene` of every node, the front camera, the small spherical
    `lights` (sphere_light's argument tuples), and `w`'s accessors, views and one buffer
    `bin_name`.bin."""
    extras = {"slfkit_content": content, **(asset_extras or {}), "units": "metres", "license": "CC0-1.0"}
    return {
        "asset": {"version": "2.0", "generator": f"slfkit content/{content}/{os.path.basename(script)}",
                  "copyright": "slfkit authors, CC0 1.0", "extras": extras},
        "extensionsUsed": list(extensions_used),
        "scene": 0,
        "scenes": [{"name": scene, "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "cameras": [front_camera()],
        "extensions": {"KHR_lights_punctual": {"lights": [sphere_light(*l) for l in lights]}},
        "accessors": w.accessors,
        "bufferViews": w.views,
        "buffers": [{"name": bin_name, "uri": bin_name + ".bin", "byteLength": len(w.bin)}],
    }


def generate(script, name, build):
    """A generator's entry point: build() -> (gltf, bin bytes, meshes), written as <name>.gltf and
    <name>.bin into argv[1], or the folder of `script` (the generator's __file__)."""
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(script))
    gltf, data, meshes = build()
    write(out, name, gltf, data, meshes)
