#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes cornell_metals.gltf + cornell_metals.bin, slfkit's bundled demo scene.

A Cornell-box-like room (metres, about 2 m on a side, open towards +Z) echoing the scenes of
Miandji et al. 2013: a gold sphere, a glossy silver box, a glossy dielectric sphere and a
perfect-specular silver ring that casts caustics, lit by an emissive ceiling quad and a small
spherical point light. See content/README.md.

Standard library only (struct, json, math). The output is deterministic: the same script givesbyte-identical files. The build never runs this script; the generated files are committed.
Geometry and the glTF writer are content/gltf_gen.py, shared with the other scenes.

Usage: python3 make_cornell_metals.py [output_folder]   (default: this script's folder)
"""

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_gen import (Writer, add_quads, box, new_geom, pbr, quad_down, quat_y, r6, sphere,  # noqa: E402
                      torus, generate)

NAME = "cornell_metals"


def room():
    """Five walls of a 2 m box, x in [-1, 1], y in [0, 2], z in [-1, 1], normals facing inward,
    open at z = +1. Returned as three geometries (white, red, green) that share one lightmap:
    the caller packs all five quads together, so they are built here in one pass."""
    quads = [
        ((-1, 0, 1), (2, 0, 0), (0, 0, -2)),    # floor, normal +Y
        ((-1, 2, -1), (2, 0, 0), (0, 0, 2)),    # ceiling, normal -Y
        ((-1, 0, -1), (2, 0, 0), (0, 2, 0)),    # back wall, normal +Z
        ((-1, 0, 1), (0, 0, -2), (0, 2, 0)),    # left wall (red), normal +X
        ((1, 0, -1), (0, 0, 2), (0, 2, 0)),     # right wall (green), normal -X
    ]
    whole = new_geom()
    add_quads(whole, quads)

    def take(first_quad, count):
        g = new_geom()
        v0, v1 = 4 * first_quad, 4 * (first_quad + count)
        for k in ("pos", "nrm", "uv0", "uv1"):
            g[k] = whole[k][v0:v1]
        g["tri"] = [tuple(i - v0 for i in t) for t in whole["tri"][2 * first_quad:2 * (first_quad + count)]]
        return g

    return take(0, 3), take(3, 1), take(4, 1)



def build():
    w = Writer()

    materials = [
        pbr("White", (0.73, 0.73, 0.73), 0.0, 1.0),
        pbr("Red", (0.63, 0.065, 0.05), 0.0, 1.0),
        pbr("Green", (0.14, 0.45, 0.091), 0.0, 1.0),
        pbr("CeilingLight", (0.78, 0.78, 0.78), 0.0, 1.0,
            emissiveFactor=[1.0, 0.85, 0.64],
            extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 16.0}}),
        pbr("Gold", (1.0, 0.766, 0.336), 1.0, 0.3, extras={"slf_conductor": "gold"}),
        pbr("Silver", (0.972, 0.960, 0.915), 1.0, 0.15, extras={"slf_conductor": "silver"}),
        pbr("BluePlastic", (0.05, 0.16, 0.6), 0.0, 0.4),
        pbr("MirrorSilver", (0.972, 0.960, 0.915), 1.0, 0.0,
            extras={"slf_conductor": "silver", "slf_perfect_specular": True}),
    ]
    mat = {m["name"]: i for i, m in enumerate(materials)}

    white, red, green = room()
    meshes = [
        {"name": "Room", "primitives": [w.primitive(white, "Room.White", mat["White"]),
                                        w.primitive(red, "Room.Red", mat["Red"]),
                                        w.primitive(green, "Room.Green", mat["Green"])]},
        {"name": "CeilingLight", "primitives": [w.primitive(quad_down(0.5, 0.5), "CeilingLight", mat["CeilingLight"])]},
        {"name": "GoldSphere", "primitives": [w.primitive(sphere(0.3, 24, 12), "GoldSphere", mat["Gold"])]},
        {"name": "SilverBox", "primitives": [w.primitive(box(0.5, 0.9, 0.5), "SilverBox", mat["Silver"])]},
        {"name": "PlasticSphere", "primitives": [w.primitive(sphere(0.22, 24, 12), "PlasticSphere", mat["BluePlastic"])]},
        {"name": "MirrorRing", "primitives": [w.primitive(torus(0.22, 0.025, 32, 12, height=0.14), "MirrorRing", mat["MirrorSilver"])]},
    ]

    nodes = [
        {"name": "CornellMetals", "children": list(range(1, 10)),
         "extras": {"tag": "slfkit-content-root"}},
        {"name": "Room", "mesh": 0},
        {"name": "CeilingLight", "mesh": 1, "translation": [0.0, 1.98, 0.0]},
        {"name": "GoldSphere", "mesh": 2, "translation": [0.42, 0.3, -0.3],
         "extras": {"tag": "gold-sphere"}},
        {"name": "SilverBox", "mesh": 3, "translation": [-0.42, 0.45, -0.45], "rotation": quat_y(-35.0),
         "extensions": {"SLF_content_tag": {"tag": "silver-box", "note": "unknown to slfkit; must survive a cook"}}},
        {"name": "PlasticSphere", "mesh": 4, "translation": [-0.4, 0.22, 0.42]},
        {"name": "MirrorRing", "mesh": 5, "translation": [0.38, 0.07, 0.42]},
        {"name": "PointLight", "translation": [-0.6, 1.2, 0.7], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"name": "Camera", "camera": 0, "translation": [0.0, 1.0, 3.4]},
        {"name": "Marker", "extras": {"tag": "empty-node"}},
    ]

    gltf = {
        "asset": {"version": "2.0", "generator": "slfkit content/cornell_metals/make_cornell_metals.py",
                  "copyright": "slfkit authors, CC0 1.0",
                  "extras": {"slfkit_content": "cornell_metals", "units": "metres",
                             "license": "CC0-1.0"}},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength", "SLF_content_tag"],
        "scene": 0,
        "scenes": [{"name": "CornellMetals", "nodes": [0]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "cameras": [{"name": "FrontView", "type": "perspective",
                     "perspective": {"yfov": r6(math.radians(45.0)), "aspectRatio": r6(4.0 / 3.0),
                                     "znear": 0.05, "zfar": 100.0}}],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"name": "SmallSphereLight", "type": "point", "color": [1.0, 0.95, 0.9], "intensity": 0.6,
             "extras": {"radius": 0.05}}]}},
        "accessors": w.accessors,
        "bufferViews": w.views,
        "buffers": [{"name": NAME, "uri": NAME + ".bin", "byteLength": len(w.bin)}],
    }
    return gltf, bytes(w.bin), meshes



if __name__ == "__main__":
    generate(__file__, NAME, build)
