// Physically plausible HRDFs without a baker: the paper's Figure 4 setup. A unit sphere
// resting on a ground plane (y = -1) shares a glossy material (Lambert + GGX with Smith
// masking and Schlick Fresnel) at GGX roughness alpha; three small spherical lights of
// different colours light it. Each HRDF value is the direct lighting integrated over each
// light's solid angle and averaged over the direction cell's solid angle (stratified), so
// highlights are as sharp as alpha makes them. Indirect light (the ground) is left out.
#pragma once

#include <cstdint>

#include "slf/raw_slf.h"

namespace slf::cook {

struct Fig4Params {
  double roughness = 0.05;  // GGX alpha (the paper: 0.5, 0.05, 0.005)
  int spatial = 32;         // spatial x spatial points over the sphere
  int m1 = 32;              // angular resolution
  int m2 = 16;
  int cell_samples = 3;     // per axis: cell_samples^2 outgoing directions per cell
  int light_samples = 16;   // per light and strategy (light cone and GGX lobe, combined by MIS)
  std::uint64_t seed = 1;
  int threads = 0;
};

// Throws std::invalid_argument for out-of-range parameters. Output is identical for any
// thread count. peak is set to the brightest light's emitted luminance.
RawSlf make_fig4_sphere(const Fig4Params& params);

} // namespace slf::cook
