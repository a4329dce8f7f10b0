// SPDX-License-Identifier: Apache-2.0
// based on: Veach 1997, PhD thesis, Sec. 9.2.2 (the multi-sample model and the balance
// heuristic: a sample x of strategy s weighs f(x) / sum_k N_k p_k(x), unbiased as long as the
// weights of the strategies that can produce x sum to one); Shirley & Chiu 1997 (the
// concentric map, used for cosine-weighted sampling of the hemisphere).
#include "point_estimators.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include <glm/geometric.hpp>

#include "slf/math/concentric_map.h"
#include "slf/cook/trace/microfacet.h"

namespace slf::cook::detail {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

// Four float lanes (GCC/Clang vector extensions; SSE on x86-64). The inner loops over the pool
// run on these: the arithmetic of each lane is the scalar formula's, in the same order (the
// ISO dialect contracts nothing into FMAs), so element-wise results equal the scalar ones;
// sums are kept per lane and added in a fixed order at the end, independent of threads.
typedef float v4f __attribute__((vector_size(16)));
typedef int v4i __attribute__((vector_size(16)));
constexpr std::size_t kLanes = 4;

inline v4f splat(float x) { return v4f{x, x, x, x}; }
inline v4f load4(const float* p) {
  v4f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline v4f select(v4i m, v4f a, v4f b) { return m ? a : b; }
inline v4f vsqrt(v4f x) {
#if defined(__SSE__)
  return _mm_sqrt_ps(x);
#else
  v4f r;
  for (std::size_t l = 0; l < kLanes; ++l) r[l] = std::sqrt(x[l]);
  return r;
#endif
}
inline v4f vmax0(v4f x) { return select(x > splat(0.0f), x, splat(0.0f)); }
inline float hsum(v4f v) { return (v[0] + v[1]) + (v[2] + v[3]); }

// Uniform float in [0, 1): a double from Rng can round up to 1.0f.
float uniform_float(Rng& rng) {
  return std::min(static_cast<float>(rng.uniform()), std::nextafter(1.0f, 0.0f));
}

bool is_black(Spectrum s) { return !(s.x > 0.0f || s.y > 0.0f || s.z > 0.0f); }

// Outgoing direction (world) of stratum (sx, sy) of a k x k jittered grid in cell (xi1, xi2)
// of the HRDF frame; below the geometric surface it is mirrored at the tangent plane
// (slf_bake.h).
glm::vec3 stratum_direction(const BakeParams& p, const TangentFrame& hrdf, glm::vec3 ng, int xi1, int xi2, int sx,
                            int sy, Rng& rng) {
  const float k = static_cast<float>(p.cell_strata);
  const glm::vec2 s((static_cast<float>(sx) + uniform_float(rng)) / k, (static_cast<float>(sy) + uniform_float(rng)) / k);
  glm::vec3 w = glm::normalize(hrdf.to_world(cell_direction(p.m1, p.m2, xi1, xi2, s)));
  const float d = glm::dot(w, ng);
  if (d < 0.0f) w = glm::normalize(w - 2.0f * d * ng);
  return w;
}

// Fills cells[xi1 * m2 + xi2] with the mean of estimate(w_o) over the cell's k x k jittered
// strata, in the fixed order both estimators share (so their random streams line up).
template <class Estimate>
void average_over_strata(const BakeParams& p, const TangentFrame& hrdf, glm::vec3 ng, Rng& rng, std::span<Spectrum> cells,
                         Estimate&& estimate) {
  const int k = p.cell_strata;
  const float inv_s = 1.0f / static_cast<float>(k * k);
  for (int xi1 = 0; xi1 < p.m1; ++xi1)
    for (int xi2 = 0; xi2 < p.m2; ++xi2) {
      Spectrum sum(0.0f);
      for (int sx = 0; sx < k; ++sx)
        for (int sy = 0; sy < k; ++sy) sum += estimate(stratum_direction(p, hrdf, ng, xi1, xi2, sx, sy, rng));
      cells[static_cast<std::size_t>(xi1 * p.m2 + xi2)] = sum * inv_s;
    }
}

// Radiance arriving at the sample point from direction wi, split into the emission of what the
// ray sees first (the direct part, which light sampling can also produce) and the light that
// surface reflects (the indirect part, which only the cosine and BSDF strategies produce), and
// the light-sampling density of wi (0 where wi sees no light that Lights samples).
struct Probe {
  Spectrum emitted{0.0f};
  Spectrum reflected{0.0f};
  float light_pdf = 0.0f;
};

Probe probe(const PointBakeContext& ctx, const SurfaceHit& hit, glm::vec3 n, glm::vec3 wi, Rng& rng) {
  const Ray ray = spawn_ray(hit, wi);
  const std::optional<SurfaceHit> next = ctx.geometry->intersect(ray);
  Ray sphere_ray = ray;
  if (next) sphere_ray.tmax = next->t;
  Probe p;
  if (const auto sphere = ctx.lights->intersect_spheres(sphere_ray)) {
    p.emitted = sphere->radiance;
    p.light_pdf = ctx.lights->pdf_sphere(sphere->light, hit.position);
    return p;
  }
  if (!next) {
    p.emitted = ctx.lights->environment(wi);
    if (!is_black(p.emitted)) p.light_pdf = ctx.lights->pdf_environment(n, wi);
    return p;
  }
  // outgoing_radiance = exact emission + one reflected path; the subtraction recovers the path
  // ((a + b) - a >= 0 in IEEE arithmetic, rounding is monotone).
  const Spectrum total = ctx.inner->outgoing_radiance(*next, -wi, rng, 1);
  const Spectrum le = ctx.inner->shading_point(*next, -wi).emitted;
  if (is_black(le)) {
    p.reflected = total;
  } else {
    p.emitted = le;
    p.reflected = glm::max(total - le, Spectrum(0.0f));
    p.light_pdf = ctx.lights->pdf_area(hit.position, *next);
  }
  return p;
}

// The smooth specular term of the point's BSDF, D G2 F / (4 wi.z wo.z) (bsdf.h), in float
// with the per-direction factors precomputed: what the shared estimator's inner loop
// evaluates for every (incident sample, outgoing direction) pair. The same formulas as
// Bsdf::eval (Walter et al. 2007, Eq. 20 and 33; Heitz 2014, Eq. 99: G2 = 1 / (1 + Lambda_i
// + Lambda_o)); the conductor Fresnel is the exact unpolarised reflectance in real
// arithmetic (PBRT 3rd ed., FrConductor, Sec. 8.2.1), algebraically equal to the complex form
// (PBRT 4th ed., Sec. 9.3.6) of fresnel_conductor.
struct SpecularKernel {
  float a2 = 1.0f;
  Bsdf::Fresnel fresnel = Bsdf::Fresnel::none;
  Spectrum f0{0.0f}, eta2{1.0f}, k2{0.0f}, eta2k2{0.0f};
  float f90 = 1.0f;

  explicit SpecularKernel(const Bsdf& b)
      : a2(b.alpha * b.alpha), fresnel(b.fresnel), f0(b.f0), eta2(b.eta * b.eta), k2(b.k * b.k),
        eta2k2(b.eta * b.eta * b.k * b.k), f90(b.f90) {}

  // GGX D(h) for the unnormalised half vector t = wi + wo: a^2 / (pi (sin^2 + a^2 cos^2)^2)
  // with sin^2 = (tx^2 + ty^2) / |t|^2 and cos^2 = tz^2 / |t|^2 (no square root; the same
  // cancellation-free form as ggx_d).
  float d(glm::vec3 t) const {
    const float len2 = glm::dot(t, t);
    const float den = t.x * t.x + t.y * t.y + a2 * t.z * t.z;
    return den > 0.0f ? a2 * len2 * len2 * kInvPi / (den * den) : 0.0f;
  }

  // d() on four lanes: the same operations in the same order.
  v4f d4(v4f tx, v4f ty, v4f tz) const {
    const v4f len2 = tx * tx + ty * ty + tz * tz;
    const v4f den = tx * tx + ty * ty + splat(a2) * tz * tz;
    const v4i ok = den > splat(0.0f);
    const v4f safe = select(ok, den, splat(1.0f));
    return select(ok, splat(a2) * len2 * len2 * splat(kInvPi) / (safe * safe), splat(0.0f));
  }

  // The conductor Fresnel of one channel on four lanes (fresnel_at's formulas).
  v4f conductor4(int ch, v4f c) const {
    const v4f cos2 = c * c, sin2 = splat(1.0f) - cos2;
    const v4f t0 = splat(eta2[ch]) - splat(k2[ch]) - sin2;
    const v4f a2pb2 = vsqrt(vmax0(t0 * t0 + splat(4.0f * eta2k2[ch])));
    const v4f t1 = a2pb2 + cos2;
    const v4f a = vsqrt(vmax0(splat(0.5f) * (a2pb2 + t0)));
    const v4f t2 = splat(2.0f) * c * a;
    const v4f rs = (t1 - t2) / (t1 + t2);
    const v4f t3 = cos2 * a2pb2 + sin2 * sin2;
    const v4f t4 = t2 * sin2;
    const v4f rp = rs * (t3 - t4) / (t3 + t4);
    return splat(0.5f) * (rp + rs);
  }

  Spectrum fresnel_at(float c) const {
    if (fresnel == Bsdf::Fresnel::schlick) {
      const float m = 1.0f - c, m2 = m * m;
      return f0 + (Spectrum(f90) - f0) * (m2 * m2 * m);
    }
    const float cos2 = c * c, sin2 = 1.0f - cos2;
    Spectrum out;
    for (int ch = 0; ch < 3; ++ch) {
      const float t0 = eta2[ch] - k2[ch] - sin2;
      const float a2pb2 = std::sqrt(std::max(0.0f, t0 * t0 + 4.0f * eta2k2[ch]));
      const float t1 = a2pb2 + cos2;
      const float a = std::sqrt(std::max(0.0f, 0.5f * (a2pb2 + t0)));
      const float t2 = 2.0f * c * a;
      const float rs = (t1 - t2) / (t1 + t2);
      const float t3 = cos2 * a2pb2 + sin2 * sin2;
      const float t4 = t2 * sin2;
      const float rp = rs * (t3 - t4) / (t3 + t4);
      out[ch] = 0.5f * (rp + rs);
    }
    return out;
  }
};

float lambda(float cos_t, float alpha) { return static_cast<float>(smith_lambda(cos_t, alpha)); }

} // namespace

void bake_point_per_direction(const PointBakeContext& ctx, const SurfaceHit& hit, Rng& rng, std::span<Spectrum> cells) {
  const BakeParams& p = *ctx.params;
  // The shading point depends on w_o only through its side of the geometric surface: built
  // once per side (every stratum direction is on the front, up to rounding at the horizon).
  const ShadingPoint front = ctx.tracer->shading_point(hit, hit.geometric_normal);
  std::optional<ShadingPoint> back;
  average_over_strata(p, hit.frame(), hit.geometric_normal, rng, cells, [&](glm::vec3 w_o) {
    if (glm::dot(w_o, hit.geometric_normal) >= 0.0f)
      return ctx.tracer->outgoing_radiance(hit, front, w_o, rng, p.direction_paths);
    if (!back) back = ctx.tracer->shading_point(hit, -hit.geometric_normal);
    return ctx.tracer->outgoing_radiance(hit, *back, w_o, rng, p.direction_paths);
  });
}

void bake_point_shared_incident(const PointBakeContext& ctx, const SurfaceHit& hit, Rng& rng,
                                std::span<Spectrum> cells) {
  const BakeParams& p = *ctx.params;
  const TangentFrame hrdf = hit.frame();
  const glm::vec3 ng = hit.geometric_normal;
  // Every w_o the bake evaluates is on the front side (stratum_direction), where the shading
  // point (frame, BSDF, emission) is the same for all of them.
  const ShadingPoint sp = ctx.tracer->shading_point(hit, ng);
  const TangentFrame& frame = sp.frame;
  const Bsdf& bsdf = sp.bsdf;
  const int strata = p.cell_strata * p.cell_strata;
  const int n_cells = p.m1 * p.m2;
  const auto cell_dirs = static_cast<std::size_t>(strata);

  // The outgoing directions of every cell's strata, in the BSDF's local frame (the same
  // jittered grid per_direction uses).
  std::vector<glm::vec3> wo(static_cast<std::size_t>(n_cells) * cell_dirs);
  {
    std::size_t at = 0;
    for (int xi1 = 0; xi1 < p.m1; ++xi1)
      for (int xi2 = 0; xi2 < p.m2; ++xi2)
        for (int sx = 0; sx < p.cell_strata; ++sx)
          for (int sy = 0; sy < p.cell_strata; ++sy)
            wo[at++] = frame.to_local(stratum_direction(p, hrdf, ng, xi1, xi2, sx, sy, rng));
  }
  if (p.max_bounces <= 0) {
    for (Spectrum& c : cells) c = sp.emitted;
    return;
  }
  // A uniform rotation of the strata per cell picks which stratum guides each of the cell's
  // BSDF samples (guide j: stratum (j + rotation) mod strata), so every stratum is equally
  // likely to guide and the guides of a cell are spread over its strata.
  const auto uniform_index = [&](int n) {
    return std::min(static_cast<int>(uniform_float(rng) * static_cast<float>(n)), n - 1);
  };
  std::vector<int> guide_rot(static_cast<std::size_t>(n_cells));
  for (int c = 0; c < n_cells; ++c) guide_rot[static_cast<std::size_t>(c)] = uniform_index(strata);

  // The shared strategies only see the smooth part of the BSDF; a BSDF without one needs none.
  const bool shared = bsdf.has_smooth();
  const int n_total = shared ? p.incident_samples : 0;
  int n_light = shared && !ctx.lights->empty()
                    ? static_cast<int>(std::floor(static_cast<float>(n_total) * p.light_fraction))
                    : 0;
  // A fraction below 1 keeps at least one cosine sample, whatever float rounding does.
  if (p.light_fraction < 1.0f && n_total > 0) n_light = std::min(n_light, n_total - 1);
  const int n_cos = n_total - n_light;
  const auto fn_cos = static_cast<float>(n_cos), fn_light = static_cast<float>(n_light);
  // Guided samples per cell. A delta lobe's samples serve only their own direction (nothing
  // else can reuse them), so there every stratum gets its own: cells x strata x guided, as
  // many as per_direction with direction_paths = guided.
  const int n_guided = bsdf.has_delta() ? std::max(p.guided_samples, 1) * strata : p.guided_samples;
  const auto fn_guided = static_cast<float>(n_guided);

  // The pool: every traced incident sample, reused by every outgoing direction of the point.
  struct Pooled {
    glm::vec3 wi;                 // local frame, wi.z > 0
    Spectrum emitted, reflected;  // L_e* and L_r* along wi
    float direct = 0.0f;          // N_c p_c + N_l p_l (a delta light: N_l P_select)
    float indirect = 0.0f;        // N_c p_c
    bool delta_light = false;
  };
  std::vector<Pooled> pool;
  pool.reserve(static_cast<std::size_t>(n_total + n_cells * n_guided));
  // Both loops stratify their first random dimension into N equal intervals (one sample each):
  // each sample is still distributed with the strategy's density, so the estimate stays
  // unbiased, but how many light samples go to each light (u.x selects it) no longer varies.
  for (int i = 0; i < n_cos; ++i) {
    // Cosine-weighted hemisphere around the shading normal: p_c = cos / pi.
    const float u0 = std::min((static_cast<float>(i) + uniform_float(rng)) / fn_cos, std::nextafter(1.0f, 0.0f));
    const glm::vec2 d = square_to_disk(glm::vec2(u0, uniform_float(rng)));
    const glm::vec3 local(d.x, d.y, std::sqrt(std::max(0.0f, 1.0f - glm::dot(d, d))));
    const glm::vec3 wi = glm::normalize(frame.to_world(local));
    if (!(local.z > 0.0f) || !(glm::dot(wi, ng) > 0.0f)) continue; // the integrand is 0 there
    const Probe pr = probe(ctx, hit, frame.n, wi, rng);
    if (is_black(pr.emitted) && is_black(pr.reflected)) continue;
    const float pc = fn_cos * local.z * kInvPi;
    pool.push_back({local, pr.emitted, pr.reflected, pc + fn_light * pr.light_pdf, pc, false});
  }
  for (int i = 0; i < n_light; ++i) {
    const float u0 = std::min((static_cast<float>(i) + uniform_float(rng)) / fn_light, std::nextafter(1.0f, 0.0f));
    const glm::vec3 u(u0, uniform_float(rng), uniform_float(rng));
    const std::optional<LightSample> ls = ctx.lights->sample(hit.position, frame.n, u);
    if (!ls || is_black(ls->radiance) || !(glm::dot(ls->wi, ng) > 0.0f)) continue;
    const glm::vec3 local = frame.to_local(ls->wi);
    if (!(local.z > 0.0f)) continue;
    const Ray shadow = spawn_ray(hit, ls->wi, ls->distance);
    if (ctx.lights->spheres_occlude(shadow, ls->sphere) || ctx.geometry->occluded(shadow)) continue;
    const float pc = fn_cos * local.z * kInvPi;
    if (ls->delta)
      pool.push_back({local, ls->radiance, Spectrum(0.0f), fn_light * ls->pdf, 0.0f, true});
    else
      pool.push_back({local, ls->radiance, Spectrum(0.0f), pc + fn_light * ls->pdf, pc, false});
  }

  // BSDF samples guided by the outgoing directions, n_guided per cell (guide j of a cell uses
  // stratum (j + rotation) mod strata). Each is its own
  // strategy (density Bsdf::pdf(w_g, .) for its guide w_g, drawn once), so the pool is
  // Veach's multi-sample model with N_c + N_l + (cells x n_guided) strategies and every
  // direction can reuse every guided sample: a sharp lobe at w_o is covered by the samples
  // that all the directions near w_o guided. The smooth mixture density of the guides is
  //   sum_g Bsdf::pdf(w_g, wi) = (sum_g P_d(w_g)) wi.z / pi + sum_g P_s(w_g) G1(w_g) D(h_g) / (4 w_g.z)
  // (bsdf.h, lobe_probabilities), kept as the diffuse total and one (w_g, scale) per guide.
  // Delta (mirror) samples belong to their own cell only: no other direction can reuse them.
  const bool rough_specular = bsdf.fresnel != Bsdf::Fresnel::none && !bsdf.mirror;
  float guide_diffuse = 0.0f;
  std::vector<float> gx, gy, gz, gscale;
  std::vector<Spectrum> delta_part(static_cast<std::size_t>(n_cells), Spectrum(0.0f));
  for (int c = 0; c < n_cells; ++c)
    for (int j = 0; j < n_guided; ++j) {
      const glm::vec3 w =
          wo[static_cast<std::size_t>(c) * cell_dirs + static_cast<std::size_t>((j + guide_rot[static_cast<std::size_t>(c)]) % strata)];
      const glm::vec2 u2(uniform_float(rng), uniform_float(rng));
      const float u_lobe = uniform_float(rng);
      if (!(w.z > 0.0f)) continue; // sample() draws nothing there: a strategy of density 0
      const glm::vec2 lobes = bsdf.lobe_probabilities(w.z);
      guide_diffuse += lobes.x;
      if (rough_specular && lobes.y > 0.0f) {
        gx.push_back(w.x);
        gy.push_back(w.y);
        gz.push_back(w.z);
        gscale.push_back(lobes.y / ((1.0f + lambda(w.z, bsdf.alpha)) * 4.0f * w.z));
      }
      const std::optional<BsdfSample> bs = bsdf.sample(w, u2, u_lobe);
      if (!bs) continue;
      const glm::vec3 wi = glm::normalize(frame.to_world(bs->wi));
      if (!(glm::dot(wi, ng) > 0.0f)) continue;
      const Probe pr = probe(ctx, hit, frame.n, wi, rng);
      if (bs->delta) {
        delta_part[static_cast<std::size_t>(c)] += bs->weight * (pr.emitted + pr.reflected) / fn_guided;
        continue;
      }
      if (is_black(pr.emitted) && is_black(pr.reflected)) continue;
      const float pc = fn_cos * bs->wi.z * kInvPi;
      pool.push_back({bs->wi, pr.emitted, pr.reflected, pc + fn_light * pr.light_pdf, pc, false});
    }

  // The guides' mixture density at every pooled sample (guides outer, so the inner loop is
  // element-wise and vectorises), then each sample's weight
  //   W = cos [L_e* / (N_c p_c + N_l p_l + sum_g p_g) + L_r* / (N_c p_c + sum_g p_g)]
  // (the balance heuristic; a delta light sample: L cos / (N_l P_select)).
  // Structure-of-arrays copies padded to whole lanes (padding: wi = +z, weight 0, which adds
  // exactly nothing below).
  const std::size_t n_pool = pool.size();
  const std::size_t n_pad = (n_pool + kLanes - 1) / kLanes * kLanes;
  std::vector<float> px(n_pad, 0.0f), py(n_pad, 0.0f), pz(n_pad, 1.0f), mix(n_pad, 0.0f);
  for (std::size_t i = 0; i < n_pool; ++i) {
    px[i] = pool[i].wi.x;
    py[i] = pool[i].wi.y;
    pz[i] = pool[i].wi.z;
    mix[i] = guide_diffuse * pool[i].wi.z * kInvPi;
  }
  const SpecularKernel kernel(bsdf);
  for (std::size_t g = 0; g < gscale.size(); ++g) {
    const v4f wx = splat(gx[g]), wy = splat(gy[g]), wz = splat(gz[g]), sc = splat(gscale[g]);
    for (std::size_t i = 0; i < n_pad; i += kLanes) {
      const v4f m = load4(&mix[i]) + sc * kernel.d4(load4(&px[i]) + wx, load4(&py[i]) + wy, load4(&pz[i]) + wz);
      std::memcpy(&mix[i], &m, sizeof m);
    }
  }
  std::vector<float> wr(n_pad, 0.0f), wgr(n_pad, 0.0f), wb(n_pad, 0.0f);
  Spectrum sum_w(0.0f), sum_fall_w(0.0f);
  // lam1_i = 1 + Lambda(wi): G2's denominator is lam1_i + Lambda(wo).
  std::vector<float> lam1_i(n_pad, 1.0f);
  for (std::size_t i = 0; i < n_pool; ++i) {
    const Pooled& s = pool[i];
    Spectrum w(0.0f);
    if (s.delta_light) {
      w = s.emitted * (s.wi.z / s.direct);
    } else {
      const float dd = s.direct + mix[i], di = s.indirect + mix[i];
      if (dd > 0.0f) w += s.emitted / dd;
      if (di > 0.0f && !is_black(s.reflected)) w += s.reflected / di;
      w *= s.wi.z;
    }
    wr[i] = w.x;
    wgr[i] = w.y;
    wb[i] = w.z;
    const float fall = static_cast<float>(diffuse_falloff(s.wi.z));
    lam1_i[i] = 1.0f + (rough_specular ? lambda(s.wi.z, bsdf.alpha) : 0.0f);
    sum_w += w;
    sum_fall_w += fall * w;
  }

  // Per cell. The diffuse terms are separable in (wi, w_o) (Lambert is constant; f_AS is
  // k (1 - (1 - wi.z/2)^5)(1 - (1 - wo.z/2)^5), Ashikhmin & Shirley 2000, Eq. 5), so every
  // sample is applied at every stratum for O(1) per cell. The specular term is not: every
  // pooled sample is evaluated at every stratum (the float kernel on four lanes, no ray, no
  // Bsdf call). Evaluating each sample at one randomly chosen stratum instead costs strata
  // times less and is unbiased, but where the lobe is narrower than a stratum it is
  // heavy-tailed (a sample lands in the lobe of the chosen stratum only rarely, with a large
  // weight): measured, the mean over 8 seeds came out 9-14% low for alpha 0.05 on 4 x 4 strata.
  // Schlick: F = f0 + (f90 - f0) m^5 with m = 1 - cos_d, so the sums are taken of the weight
  // times the kernel (A) and times m^5 (B), and the colour is f0 A + (f90 - f0) B.
  const bool coupled = bsdf.coupled_rs < 1.0f && std::max(bsdf.coupled.x, std::max(bsdf.coupled.y, bsdf.coupled.z)) > 0.0f;
  const Spectrum coupled_k = coupled ? bsdf.coupled * (28.0f / (23.0f * std::numbers::pi_v<float>) * (1.0f - bsdf.coupled_rs))
                                     : Spectrum(0.0f);
  const Spectrum lambert_k = bsdf.lambert * kInvPi;
  const float inv_strata = 1.0f / static_cast<float>(strata);
  const bool schlick = kernel.fresnel == Bsdf::Fresnel::schlick;
  std::vector<float> lam_o(cell_dirs);
  for (int c = 0; c < n_cells; ++c) {
    const glm::vec3* w_cell = wo.data() + static_cast<std::size_t>(c) * cell_dirs;
    float valid = 0.0f, fall_o = 0.0f;
    for (std::size_t s = 0; s < cell_dirs; ++s) {
      if (!(w_cell[s].z > 0.0f)) continue;
      valid += 1.0f;
      fall_o += static_cast<float>(diffuse_falloff(w_cell[s].z));
      if (rough_specular) lam_o[s] = lambda(w_cell[s].z, bsdf.alpha);
    }
    Spectrum L = sp.emitted + delta_part[static_cast<std::size_t>(c)] +
                 (lambert_k * sum_w * valid + coupled_k * sum_fall_w * fall_o) * inv_strata;
    if (rough_specular && valid > 0.0f) {
      v4f ar = splat(0.0f), ag = ar, ab = ar, br = ar, bg = ar, bb = ar;
      for (std::size_t st = 0; st < cell_dirs; ++st) {
        const glm::vec3 w = w_cell[st];
        if (!(w.z > 0.0f)) continue;
        const v4f wx = splat(w.x), wy = splat(w.y), wz = splat(w.z), lo = splat(lam_o[st]),
                  a2_4pi_wz = splat(kernel.a2 * kInvPi * 0.25f / w.z), a2 = splat(kernel.a2);
        for (std::size_t i = 0; i < n_pad; i += kLanes) {
          const v4f ix = load4(&px[i]), iy = load4(&py[i]), iz = load4(&pz[i]);
          const v4f tx = ix + wx, ty = iy + wy, tz = iz + wz;
          const v4f xy2 = tx * tx + ty * ty, z2 = tz * tz;
          const v4f len2 = xy2 + z2;
          // D(t) = a2 |t|^4 / (pi den^2) (SpecularKernel::d) times G2 / (4 wi.z wo.z), with
          // G2 = 1 / (1 + Lambda_i + Lambda_o), as one quotient; 0 where t = 0.
          const v4f den = xy2 + a2 * z2;
          const v4i ok = den > splat(0.0f);
          const v4f safe = select(ok, den, splat(1.0f));
          const v4f scale = select(ok, a2_4pi_wz * len2 * len2 / (safe * safe * (load4(&lam1_i[i]) + lo) * iz),
                                   splat(0.0f));
          const v4f cos_raw = (ix * tx + iy * ty + iz * tz) / vsqrt(select(ok, len2, splat(1.0f)));
          const v4f cos_d = select(cos_raw > splat(0.0f), select(cos_raw < splat(1.0f), cos_raw, splat(1.0f)), splat(0.0f));
          const v4f sr = load4(&wr[i]) * scale, sg = load4(&wgr[i]) * scale, sb = load4(&wb[i]) * scale;
          if (schlick) {
            const v4f m = splat(1.0f) - cos_d, m2 = m * m, m5 = m2 * m2 * m;
            ar += sr, ag += sg, ab += sb;
            br += sr * m5, bg += sg * m5, bb += sb * m5;
          } else {
            ar += kernel.conductor4(0, cos_d) * sr;
            ag += kernel.conductor4(1, cos_d) * sg;
            ab += kernel.conductor4(2, cos_d) * sb;
          }
        }
      }
      Spectrum spec(hsum(ar), hsum(ag), hsum(ab));
      if (schlick) spec = kernel.f0 * spec + (Spectrum(kernel.f90) - kernel.f0) * Spectrum(hsum(br), hsum(bg), hsum(bb));
      L += spec * inv_strata;
    }
    cells[static_cast<std::size_t>(c)] = L;
  }
}

} // namespace slf::cook::detail
