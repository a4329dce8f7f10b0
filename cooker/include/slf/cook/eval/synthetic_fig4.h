// SPDX-License-Identifier: Apache-2.0
// Physically plausible HRDFs without a baker: the paper's Figure 4 setup. A unit sphere
// resting on a ground plane (y = -1) shares a glossy material (a near-Lambert diffuse term
// coupled to a GGX specular layer with Smith masking and Schlick Fresnel) at GGX roughness
// alpha; three small spherical lights of different colours light it. Each HRDF value is the
// direct lighting integrated over each light's solid angle and averaged over the direction
// cell's solid angle (stratified), so highlights are as sharp as alpha makes them. Indirect
// light (the ground) is left out. The scene, the BRDF and the estimators are in fig4_scene.h.
#pragma once

#include <cstdint>

#include "slf/core/raw_slf.h"

namespace slf::cook {

struct Fig4Params {
  double roughness = 0.05;  // GGX alpha (the paper: 0.5, 0.05, 0.005)
  int spatial = 32;         // spatial x spatial points over the sphere
  int m1 = 32;              // angular resolution
  int m2 = 16;
  int cell_samples = 3;     // per axis: cell_samples^2 strata of outgoing directions per cell
  int light_samples = 16;   // per stratum, light and strategy (light cone and GGX lobe, combined
                            // by MIS); each of a stratum's light_samples sample pairs has its own
                            // outgoing direction in the stratum (fig4::cell_radiance)
  std::uint64_t seed = 1;
  int threads = 0;
};

// Returns spatial^2 HRDFs of m1 x m2 (point j * spatial + i: azimuth 2 pi (i + 0.5) / spatial,
// cos(theta) = y = 1 - 2 (j + 0.5) / spatial; tangent along d/dphi), in linear YCbCr, named
// "fig4_sphere_a<roughness>". Throws std::invalid_argument naming the parameter, its value and
// the valid range: roughness in (0, 1], spatial in [1, 1024], m1 and m2 in [1, 256],
// cell_samples in [1, 16], light_samples in [1, 1024]. Output is bit-identical for any thread
// count (0: all cores). peak is set to the brightest light's emitted luminance. Cost grows as
// spatial^2 m1 m2 cell_samples^2 light_samples: the defaults take a few seconds on 2 cores.
RawSlf make_fig4_sphere(const Fig4Params& params);

} // namespace slf::cook
