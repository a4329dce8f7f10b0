// SPDX-License-Identifier: Apache-2.0
// Measured complex refractive indices (eta + i k) of gold and silver, one point sample per RGB
// channel, for conductor materials (scene.h: Conductor).
//
// based on: ../shared/data/METAL_IOR.md, which interpolates linearly (in wavelength) two
// tabulations: S. Babar and J. H. Weaver, "Optical constants of Cu, Ag, and Au revisited",
// Appl. Opt. 54, 477-481 (2015) (refractiveindex.info database, CC0), and pbrt-v4's
// spectrum.cpp arrays Au_eta/Au_k/Ag_eta/Ag_k. Every preset here uses R/G/B = 650/550/450 nm.
// The default presets ("gold", "silver") are Babar & Weaver 2015: a citable bulk measurement
// in the public domain; the pbrt-v4 values are kept as "gold-pbrt" and "silver-pbrt" because
// the two tables disagree (silver n ~0.05 vs ~0.13, gold k at 550 nm ~2.39 vs ~2.71) and a
// comparison against pbrt renders needs pbrt's numbers.
//
// Point samples are not a spectral integration: an "effective RGB" IOR integrated against the
// CIE matching functions differs (see the notes in METAL_IOR.md).
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include <glm/vec3.hpp>

namespace slf::cook {

struct MetalIor {
  std::string_view name;   // the value of a material's extras "slf_conductor"
  std::string_view source; // which table, for reports
  glm::vec3 eta;           // real part n per R, G, B
  glm::vec3 k;             // extinction coefficient per R, G, B
};

inline constexpr std::array<MetalIor, 4> kMetalIorPresets{{
    {"gold", "Babar & Weaver 2015, 650/550/450 nm", {0.1111f, 0.2917f, 1.4733f},
     {3.5041f, 2.3914f, 1.7702f}},
    {"silver", "Babar & Weaver 2015, 650/550/450 nm", {0.0495f, 0.0510f, 0.0520f},
     {4.4114f, 3.5769f, 2.6747f}},
    {"gold-pbrt", "pbrt-v4 Au_eta/Au_k, 650/550/450 nm", {0.1678f, 0.3504f, 1.5085f},
     {3.1378f, 2.7141f, 1.8788f}},
    {"silver-pbrt", "pbrt-v4 Ag_eta/Ag_k, 650/550/450 nm", {0.1394f, 0.1248f, 0.1517f},
     {4.1288f, 3.3396f, 2.4704f}},
}};

// The preset called `name` (exact, case-sensitive), or nullopt.
constexpr std::optional<MetalIor> find_metal_ior(std::string_view name) {
  for (const MetalIor& m : kMetalIorPresets)
    if (m.name == name) return m;
  return std::nullopt;
}

// Normal-incidence Fresnel reflectance against vacuum: ((n-1)^2 + k^2) / ((n+1)^2 + k^2),
// per channel. METAL_IOR.md lists these F0 values, so tests can check the presets against it.
constexpr glm::vec3 conductor_f0(glm::vec3 eta, glm::vec3 k) {
  glm::vec3 f{};
  for (int c = 0; c < 3; ++c) {
    const float a = (eta[c] - 1.0f) * (eta[c] - 1.0f) + k[c] * k[c];
    const float b = (eta[c] + 1.0f) * (eta[c] + 1.0f) + k[c] * k[c];
    f[c] = a / b;
  }
  return f;
}

} // namespace slf::cook
