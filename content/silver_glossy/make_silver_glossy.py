#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes silver_glossy.gltf and silver_glossy.bin: a scene in the spirit of Figure 1 of Miandji
et al. 2013, silver and glossy objects of several roughnesses on a near-diffuse plane, lit by ten
small spherical lights of varied colours, so that every object shows a different set of sharp
or blurred coloured highlights.

- SilverSphere: a UV sphere (radius 0.22 m), silver with the measured complex IOR
  (extras.slf_conductor "silver", docs/import.md), roughness 0.15 (GGX alpha 0.0225).
- SilverTorus: a torus around +Y (major radius 0.2 m, tube radius 6 cm) lying on the plane,
  silver, roughness 0.35 (alpha 0.1225).
- GlossySphere: a UV sphere (radius 0.16 m), a red glTF dielectric (metallic 0, Ashikhmin-Shirley
  diffuse under GGX, docs/bake.md), roughness 0.25 (alpha 0.0625).
- GlossyBox: a 0.3 m cube turned 30 degrees about +Y, a blue dielectric, roughness 0.5
  (alpha 0.25): the rougher glossy object.
- Floor: 3 m x 3 m at y = 0, a warm white with roughness 0.9 (alpha 0.81): near-diffuse.
- Lights: ten KHR_lights_punctual point lights with extras.radius (small spheres of uniform
  radiance, 4.5-7 cm), 1.0-1.6 m from the centre at heights 0.35-1.6 m.

Every object has its own TEXCOORD_1 lightmap chart without overlaps (gltf_gen.py), so the cook
places its texels in TEXCOORD_1. cook.json cooks the paper's settings at the paper's scale
(128 x 128 texels per object). See content/README.md.

Standard library only; deterministic (the same script gives byte-identical files). The build
never runs this script; the generated files are committed.

Usage: python3 make_silver_glossy.py [output_folder]   (default: this script's folder)
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_gen import (Writer, box, camera_node, document, floor_quad, generate, light_nodes,  # noqa: E402
                      pbr, quat_y, sphere, torus)

NAME = "silver_glossy"
PLANE = 3.0  # metres on a side, centred under the objects

CAMERA = (0.0, 1.15, 1.55)  # the camera node's position; it looks along -Z, pitched down
LOOK_AT = (0.0, 0.12, 0.0)  # the point at the centre of the view

# name, position, radius (m), linear RGB radiance of the light's surface.
LIGHTS = [
    ("WarmKey", (1.2, 1.45, 0.9), 0.06, (55.0, 42.0, 28.0)),
    ("CoolFill", (-1.4, 1.1, 0.6), 0.07, (16.0, 24.0, 38.0)),
    ("WhiteTop", (0.1, 1.6, -0.3), 0.05, (40.0, 40.0, 40.0)),
    ("RedLow", (-1.0, 0.35, -1.1), 0.05, (42.0, 7.0, 5.0)),
    ("GreenLow", (1.3, 0.4, -0.7), 0.05, (7.0, 36.0, 9.0)),
    ("BlueBack", (-0.3, 0.9, -1.5), 0.06, (8.0, 14.0, 45.0)),
    ("AmberFront", (-0.5, 0.6, 1.45), 0.06, (36.0, 22.0, 6.0)),
    ("MagentaSide", (1.55, 0.7, 0.1), 0.05, (34.0, 6.0, 30.0)),
    ("CyanSide", (-1.5, 0.5, -0.3), 0.05, (6.0, 30.0, 34.0)),
    ("PaleYellow", (0.7, 1.2, 1.3), 0.045, (45.0, 42.0, 24.0)),
]

SILVER = (0.972, 0.960, 0.915)  # base colour (ignored by the conductor; for other viewers)


def build():
    w = Writer()
    materials = [
        pbr("SilverGlossy", SILVER, 1.0, 0.15, extras={"slf_conductor": "silver"}),
        pbr("SilverRough", SILVER, 1.0, 0.35, extras={"slf_conductor": "silver"}),
        pbr("RedGlossy", (0.6, 0.07, 0.05), 0.0, 0.25),
        pbr("BlueRough", (0.08, 0.2, 0.6), 0.0, 0.5),
        pbr("NearDiffuse", (0.8, 0.76, 0.7), 0.0, 0.9),
    ]
    silver_r, torus_major, torus_minor, glossy_r, box_side = 0.22, 0.2, 0.06, 0.16, 0.3
    meshes = [
        {"name": "SilverSphere", "primitives": [w.primitive(sphere(silver_r, 48, 24), "SilverSphere", 0)]},
        {"name": "SilverTorus", "primitives": [w.primitive(torus(torus_major, torus_minor, 64, 16), "SilverTorus", 1)]},
        {"name": "GlossySphere", "primitives": [w.primitive(sphere(glossy_r, 48, 24), "GlossySphere", 2)]},
        {"name": "GlossyBox", "primitives": [w.primitive(box(box_side, box_side, box_side), "GlossyBox", 3)]},
        {"name": "Floor", "primitives": [w.primitive(floor_quad(PLANE), "Floor", 4)]},
    ]
    nodes = [
        {"name": "SilverSphere", "mesh": 0, "translation": [-0.35, silver_r, -0.2]},
        {"name": "SilverTorus", "mesh": 1, "translation": [0.35, torus_minor, -0.25]},
        {"name": "GlossySphere", "mesh": 2, "translation": [0.3, glossy_r, 0.35]},
        {"name": "GlossyBox", "mesh": 3, "translation": [-0.3, box_side / 2, 0.4], "rotation": quat_y(30.0)},
        {"name": "Floor", "mesh": 4},
    ]
    # From the front and above, pitched down towards LOOK_AT in the middle of the group.
    nodes += light_nodes(LIGHTS) + [camera_node(CAMERA, LOOK_AT)]
    gltf = document(w, NAME, __file__, "SilverGlossy", nodes, meshes, materials, LIGHTS, NAME)
    return gltf, bytes(w.bin), meshes


if __name__ == "__main__":
    generate(__file__, NAME, build)
