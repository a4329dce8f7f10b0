#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes disk_light.gltf and disk_light.bin: a scene in the spirit of Figure 1 of Miandji et
al. 2013, gold and glossy objects on a near-diffuse plane under a disk area light, with three
small coloured spherical lights beside it, so that the objects show both the disk's broad
reflection and the small lights' sharp highlights, and the plane soft and hard shadows.

- GoldSphere: a UV sphere (radius 0.22 m), gold with the measured complex IOR
  (extras.slf_conductor "gold", docs/import.md), roughness 0.2 (GGX alpha 0.04).
- GoldBox: a box 0.28 x 0.42 x 0.28 m turned 35 degrees about +Y, the same gold material.
- GlossySphere: a UV sphere (radius 0.17 m), a teal glTF dielectric (metallic 0,
  Ashikhmin-Shirley diffuse under GGX, docs/bake.md), roughness 0.3 (alpha 0.09).
- Floor: 3 m x 3 m at y = 0, a warm white with roughness 0.9 (alpha 0.81): near-diffuse.
- DiskLight: a disk of radius 0.3 m, 1.3 m above the plane, facing down; its material emits
  (emissiveFactor x KHR_materials_emissive_strength), so the importer makes it an area light
  (one-sided: it emits downwards only). It is an object of the surface light field as well,
  baked like the Cornell scene's ceiling light.
- Lights: three KHR_lights_punctual point lights with extras.radius (small spheres of uniform
  radiance, 5-7 cm), 1.4-1.6 m from the centre at heights 0.45-0.9 m.

Every object has its own TEXCOORD_1 lightmap chart without overlaps (gltf_gen.py), so the cook
places its texels in TEXCOORD_1. cook.json cooks the paper's settings at the paper's scale
(128 x 128 texels per object). See content/README.md.

Standard library only; deterministic (the same script gives byte-identical files). The build
never runs this script; the generated files are committed.

Usage: python3 make_disk_light.py [output_folder]   (default: this script's folder)
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_gen import (Writer, box, camera_node, disk, document, floor_quad, generate,  # noqa: E402
                      light_nodes, pbr, quat_y, sphere)

NAME = "disk_light"
PLANE = 3.0         # metres on a side, centred under the objects
DISK_RADIUS = 0.3   # metres
DISK_HEIGHT = 1.3   # metres above the plane
# The disk's emitted radiance: emissiveFactor x emissiveStrength (linear RGB).
DISK_COLOR = [1.0, 0.9, 0.75]
DISK_STRENGTH = 4.0

CAMERA = (0.0, 1.15, 1.55)  # the camera node's position; it looks along -Z, pitched down
LOOK_AT = (0.0, 0.12, 0.0)  # the point at the centre of the view

# name, position, radius (m), linear RGB radiance of the light's surface.
LIGHTS = [
    ("WarmSide", (1.3, 0.9, 0.8), 0.06, (50.0, 38.0, 24.0)),
    ("CoolSide", (-1.4, 0.7, 0.5), 0.07, (14.0, 22.0, 40.0)),
    ("RedBack", (0.4, 0.45, -1.4), 0.05, (42.0, 10.0, 6.0)),
]

GOLD = (1.0, 0.766, 0.336)  # base colour (ignored by the conductor; for other viewers)


def build():
    w = Writer()
    materials = [
        pbr("Gold", GOLD, 1.0, 0.2, extras={"slf_conductor": "gold"}),
        pbr("TealGlossy", (0.08, 0.35, 0.3), 0.0, 0.3),
        pbr("NearDiffuse", (0.8, 0.76, 0.7), 0.0, 0.9),
        pbr("DiskLight", (0.78, 0.78, 0.78), 0.0, 1.0, emissiveFactor=DISK_COLOR,
            extensions={"KHR_materials_emissive_strength": {"emissiveStrength": DISK_STRENGTH}}),
    ]
    gold_r, box_size, glossy_r = 0.22, (0.28, 0.42, 0.28), 0.17
    meshes = [
        {"name": "GoldSphere", "primitives": [w.primitive(sphere(gold_r, 48, 24), "GoldSphere", 0)]},
        {"name": "GoldBox", "primitives": [w.primitive(box(*box_size), "GoldBox", 0)]},
        {"name": "GlossySphere", "primitives": [w.primitive(sphere(glossy_r, 48, 24), "GlossySphere", 1)]},
        {"name": "Floor", "primitives": [w.primitive(floor_quad(PLANE), "Floor", 2)]},
        {"name": "DiskLight", "primitives": [w.primitive(disk(DISK_RADIUS, 64, 4, facing=-1), "DiskLight", 3)]},
    ]
    nodes = [
        {"name": "GoldSphere", "mesh": 0, "translation": [-0.35, gold_r, -0.15]},
        {"name": "GoldBox", "mesh": 1, "translation": [0.35, box_size[1] / 2, -0.25], "rotation": quat_y(35.0)},
        {"name": "GlossySphere", "mesh": 2, "translation": [0.05, glossy_r, 0.4]},
        {"name": "Floor", "mesh": 3},
        {"name": "DiskLight", "mesh": 4, "translation": [0.0, DISK_HEIGHT, 0.0]},
    ]
    # From the front and above, pitched down towards LOOK_AT in the middle of the group (the
    # disk is above the top of the view).
    nodes += light_nodes(LIGHTS) + [camera_node(CAMERA, LOOK_AT)]
    gltf = document(w, NAME, __file__, "DiskLight", nodes, meshes, materials, LIGHTS, NAME,
                    extensions_used=("KHR_lights_punctual", "KHR_materials_emissive_strength"))
    return gltf, bytes(w.bin), meshes


if __name__ == "__main__":
    generate(__file__, NAME, build)
