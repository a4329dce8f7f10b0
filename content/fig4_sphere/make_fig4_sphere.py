#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the Figure 4 scene of Miandji et al. 2013 as glTF, in three roughnesses:
fig4_alpha_0_5.gltf, fig4_alpha_0_05.gltf and fig4_alpha_0_005.gltf, sharing fig4_sphere.bin.

A glossy unit sphere on a ground plane (y = -1), both with one material, lit by three small
coloured spherical lights and nothing else (no sky). The lights, the albedo and the GGX alpha
are those of the synthetic Figure 4 generator (cooker/src/eval/synthetic_fig4.cpp,
make_fig4_scene), so the baked sweep can be set beside the synthetic one. glTF's roughness is
sqrt(alpha) (alpha = roughness^2); a point light with extras.radius r emits the uniform
radiance color * intensity / (pi r^2), so intensity = L pi r^2 for the synthetic radiance L.
See content/README.md.

Standard library only; deterministic (the same script gives byte-identical files). The build
never runs this script; the generated files are committed.

Usage: python3 make_fig4_sphere.py [output_folder]   (default: this script's folder)
"""

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_gen import (Writer, camera_node, document, floor_quad, light_nodes, pbr, r6, sphere,  # noqa: E402
                      write)

BIN = "fig4_sphere"
ALPHAS = [("0_5", 0.5), ("0_05", 0.05), ("0_005", 0.005)]

# make_fig4_scene: centre, radius, linear RGB radiance.
LIGHTS = [
    ("WarmLight", (2.6, 2.8, 1.4), 0.12, (1.0 * 40.0, 0.8 * 40.0, 0.6 * 40.0)),
    ("CoolLight", (-3.2, 1.2, 1.6), 0.15, (0.6 * 30.0, 0.8 * 30.0, 1.0 * 30.0)),
    ("WhiteLight", (0.8, -0.3, -4.2), 0.10, (25.0, 25.0, 25.0)),
]
ALBEDO = (0.5, 0.35, 0.25)  # GlossyMaterial::albedo
GROUND = 8.0                # metres on a side, centred under the sphere


def build():
    w = Writer()
    meshes_geometry = [("Sphere", sphere(1.0, 48, 24)), ("Ground", floor_quad(GROUND))]
    # One buffer for the three files: accessors do not depend on the material.
    prims = [(name, w.primitive(g, name, 0)) for name, g in meshes_geometry]
    scenes = []
    for tag, alpha in ALPHAS:
        roughness = r6(math.sqrt(alpha))
        material = pbr("Glossy", ALBEDO, 0.0, roughness)
        meshes = [{"name": name, "primitives": [dict(p)]} for name, p in prims]
        nodes = [
            {"name": "Sphere", "mesh": 0},
            {"name": "Ground", "mesh": 1, "translation": [0.0, -1.0, 0.0]},
        ]
        # Front view, slightly from above: at (0, 1.2, 4.8), pitched down towards the centre.
        nodes += light_nodes(LIGHTS) + [camera_node((0.0, 1.2, 4.8))]
        gltf = document(w, "fig4_sphere", __file__, f"Figure4Alpha{tag}", nodes, meshes, [material], LIGHTS, BIN,
                        asset_extras={"ggx_alpha": alpha})
        scenes.append((f"fig4_alpha_{tag}", gltf, meshes))
    return scenes, bytes(w.bin)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    scenes, data = build()
    with open(os.path.join(out, BIN + ".bin"), "wb") as f:
        f.write(data)
    for name, gltf, meshes in scenes:
        write(out, name, gltf, None, meshes)
    print(f"{BIN}.bin: {len(data)} bytes")


if __name__ == "__main__":
    main()
