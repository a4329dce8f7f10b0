// SPDX-License-Identifier: Apache-2.0
// The microfacet math every part of the cooker shares, in double precision: the GGX
// (Trowbridge-Reitz) distribution, Smith masking and shadowing, Schlick's Fresnel and the
// Ashikhmin-Shirley diffuse falloff, in the tangent frame (z = normal). The bake's float
// kernels (ggx_float.h) are tested against these, and the synthetic Figure 4 generator
// (eval/fig4_scene.h) builds its BRDF from them: the product never depends on the research
// harness (STYLE.md 14).
#pragma once

namespace slf::cook {

// GGX / Trowbridge-Reitz normal distribution D(h) for cos(theta_h) = h.z (Walter et al. 2007,
// Eq. 33); 0 for h.z <= 0. Normalised: the integral of D(h) h.z over the hemisphere is 1.
double ggx_d(double cos_h, double alpha);
// Smith's Lambda for GGX (Heitz 2014, Eq. 86) for a direction with cos(theta) = cos_t > 0.
double smith_lambda(double cos_t, double alpha);
// Smith masking G1 = 1 / (1 + Lambda) (Walter et al. 2007, Eq. 34); 0 for cos_t <= 0.
double smith_g1(double cos_t, double alpha);
// Height-correlated masking-shadowing G2 = 1 / (1 + Lambda(wi) + Lambda(wo)) (Heitz 2014,
// Eq. 99); symmetric in its arguments, which keeps the BRDF reciprocal. 0 below the horizon.
double smith_g2(double cos_i, double cos_o, double alpha);
// Schlick's Fresnel approximation F0 + (1 - F0)(1 - cos)^5, cos clamped to [0, 1].
double fresnel_schlick(double f0, double cos_d);

// Ashikhmin & Shirley's diffuse falloff 1 - (1 - cos/2)^5: the diffuse term fades where the
// Fresnel reflection of the specular layer takes the energy (grazing angles).
double diffuse_falloff(double cos_t);

} // namespace slf::cook
