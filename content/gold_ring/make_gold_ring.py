#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes gold_ring.gltf and gold_ring.bin: a scene in the spirit of Figure 1 (c) of Miandji et
al. 2013, a gold ring with a perfectly specular surface standing on a near-diffuse plane, lit by
six small spherical lights of different colours, so that the ring casts caustics on the plane
(light focused by its inner wall, like a bangle on a table).

- Ring: a torus around +Y (major radius 0.35 m, a tube 6 cm across and 16 cm tall), gold with
  the measured complex IOR (extras.slf_conductor "gold", docs/bake.md) and a delta mirror
  (extras.slf_perfect_specular), lying on the plane.
- Plane: 3 m x 3 m at y = 0, a warm white with roughness 0.9 (GGX alpha 0.81): near-diffuse.
- Lights: six KHR_lights_punctual point lights with extras.radius (small spheres of uniform
  radiance), in a ring of radius 1.1-1.6 m at heights 0.35-1.4 m, so that each makes its own
  caustic and highlight.

cook.json cooks the paper's settings at the paper's scale: 128 x 128 texels per object (the
ring's lightmap chart and the plane's), 32 x 16 directions, tau = 32 for the plane and one
cluster for the ring, as the paper did, k = 16, t = 32/16/16. content/README.md has the numbers.

Standard library only; deterministic (the same script gives byte-identical files). The build
never runs this script; the generated files are committed.

Usage: python3 make_gold_ring.py [output_folder]   (default: this script's folder)
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_gen import (Writer, camera_node, document, floor_quad, generate, light_nodes, pbr,  # noqa: E402
                      torus)

NAME = "gold_ring"
PLANE = 3.0  # metres on a side, centred under the ring

# name, position, radius (m), linear RGB radiance of the light's surface.
LIGHTS = [
    ("WarmKey", (1.2, 1.4, 0.9), 0.06, (60.0, 46.0, 30.0)),
    ("CoolFill", (-1.4, 1.0, 0.5), 0.08, (18.0, 26.0, 40.0)),
    ("WhiteBack", (0.2, 1.2, -1.5), 0.05, (50.0, 50.0, 50.0)),
    ("RedGrazing", (-0.9, 0.35, -1.1), 0.05, (45.0, 8.0, 5.0)),
    ("GreenGrazing", (1.3, 0.4, -0.6), 0.05, (8.0, 40.0, 10.0)),
    ("AmberLow", (-0.2, 0.6, 1.5), 0.07, (35.0, 22.0, 6.0)),
]


def build():
    w = Writer()
    materials = [
        pbr("GoldMirror", (1.0, 0.766, 0.336), 1.0, 0.0,
            extras={"slf_conductor": "gold", "slf_perfect_specular": True}),
        pbr("NearDiffuse", (0.8, 0.76, 0.7), 0.0, 0.9),
    ]
    ring_height = 0.16
    meshes = [
        {"name": "Ring", "primitives": [w.primitive(torus(0.35, 0.03, 64, 16, height=ring_height), "Ring", 0)]},
        {"name": "Plane", "primitives": [w.primitive(floor_quad(PLANE), "Plane", 1)]},
    ]
    nodes = [
        {"name": "Ring", "mesh": 0, "translation": [0.0, ring_height / 2, 0.0]},
        {"name": "Plane", "mesh": 1},
    ]
    # From the front and above, looking down at the ring: at (0, 1.5, 2.0), pitched down.
    nodes += light_nodes(LIGHTS) + [camera_node((0.0, 1.5, 2.0))]
    gltf = document(w, NAME, __file__, "GoldRing", nodes, meshes, materials, LIGHTS, NAME)
    return gltf, bytes(w.bin), meshes


if __name__ == "__main__":
    generate(__file__, NAME, build)
