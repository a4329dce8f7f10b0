// based on: Veach 1997, PhD thesis, Sec. 9.2.2 (the multi-sample model and the balance
// heuristic: a sample x of strategy s weighs f(x) / sum_k N_k p_k(x), unbiased as long as the
// weights of the strategies that can produce x sum to one); Shirley & Chiu 1997 (the
// concentric map, used for cosine-weighted sampling of the hemisphere).
#include "point_estimators.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "slf/concentric_map.h"

namespace slf::cook::detail {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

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

// One shared incident sample, in the BSDF's local frame, with the strategy-count-weighted
// density sums of Veach's balance heuristic that do not depend on w_o.
struct Incident {
  glm::vec3 wi{0.0f, 0.0f, 1.0f};
  Spectrum emitted{0.0f};
  Spectrum reflected{0.0f};
  float direct_density = 0.0f;   // N_c p_c + N_l p_l (a delta light: N_l P_select)
  float indirect_density = 0.0f; // N_c p_c
  bool delta = false;
};

} // namespace

void bake_point_per_direction(const PointBakeContext& ctx, const SurfaceHit& hit, Rng& rng, std::span<Spectrum> cells) {
  const BakeParams& p = *ctx.params;
  average_over_strata(p, hit.frame(), hit.geometric_normal, rng, cells, [&](glm::vec3 w_o) {
    return ctx.tracer->outgoing_radiance(hit, w_o, rng, p.direction_paths);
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
  const bool reflects = p.max_bounces > 0;

  // The shared strategies only see the smooth part of the BSDF; a BSDF without one needs none.
  const bool shared = reflects && bsdf.has_smooth();
  const int n_total = shared ? p.incident_samples : 0;
  int n_light = shared && !ctx.lights->empty()
                    ? static_cast<int>(std::floor(static_cast<float>(n_total) * p.light_fraction))
                    : 0;
  // A fraction below 1 keeps at least one cosine sample, whatever float rounding does.
  if (p.light_fraction < 1.0f && n_total > 0) n_light = std::min(n_light, n_total - 1);
  const int n_cos = n_total - n_light;
  const auto fn_cos = static_cast<float>(n_cos), fn_light = static_cast<float>(n_light);
  const int n_guided = !reflects ? 0 : bsdf.has_delta() ? std::max(p.guided_samples, 1) : p.guided_samples;
  const auto fn_guided = static_cast<float>(n_guided);

  std::vector<Incident> incident;
  incident.reserve(static_cast<std::size_t>(n_total));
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
    const float pc = local.z * kInvPi;
    incident.push_back({local, pr.emitted, pr.reflected, fn_cos * pc + fn_light * pr.light_pdf, fn_cos * pc, false});
  }
  for (int i = 0; i < n_light; ++i) {
    const float u0 = std::min((static_cast<float>(i) + uniform_float(rng)) / fn_light, std::nextafter(1.0f, 0.0f));
    const glm::vec3 u(u0, uniform_float(rng), uniform_float(rng));
    const std::optional<LightSample> ls = ctx.lights->sample(hit.position, frame.n, u);
    if (!ls || is_black(ls->radiance) || !(glm::dot(ls->wi, ng) > 0.0f)) continue;
    const glm::vec3 local = frame.to_local(ls->wi);
    if (!(local.z > 0.0f) || ctx.geometry->occluded(spawn_ray(hit, ls->wi, ls->distance))) continue;
    const float density = ls->delta ? fn_light * ls->pdf : fn_cos * local.z * kInvPi + fn_light * ls->pdf;
    incident.push_back({local, ls->radiance, Spectrum(0.0f), density, 0.0f, ls->delta});
  }

  average_over_strata(p, hrdf, ng, rng, cells, [&](glm::vec3 w_o) {
    const glm::vec3 wo = frame.to_local(w_o);
    Spectrum L = sp.emitted;
    if (wo.z > 0.0f) {
      // Shared samples: f L cos / (N_c p_c + N_l p_l + N_b p_b(.|w_o)) per sample; the
      // indirect part has no light strategy in its sum.
      for (const Incident& s : incident) {
        const Spectrum f = bsdf.eval(wo, s.wi);
        if (is_black(f)) continue;
        if (s.delta) {
          L += f * s.emitted * (s.wi.z / s.direct_density);
          continue;
        }
        const float pb = fn_guided * bsdf.pdf(wo, s.wi);
        Spectrum li = s.emitted / (s.direct_density + pb);
        if (!is_black(s.reflected)) li += s.reflected / (s.indirect_density + pb);
        L += f * li * s.wi.z;
      }
      // Samples guided by w_o: the same weights for smooth lobes; a delta lobe has only
      // this strategy, weight 1.
      for (int j = 0; j < n_guided; ++j) {
        const glm::vec2 u2(uniform_float(rng), uniform_float(rng));
        const std::optional<BsdfSample> bs = bsdf.sample(wo, u2, uniform_float(rng));
        if (!bs) continue;
        const glm::vec3 wi = glm::normalize(frame.to_world(bs->wi));
        if (!(glm::dot(wi, ng) > 0.0f)) continue;
        const Probe pr = probe(ctx, hit, frame.n, wi, rng);
        if (bs->delta) {
          L += bs->weight * (pr.emitted + pr.reflected) / fn_guided;
          continue;
        }
        const Spectrum f = bsdf.eval(wo, bs->wi);
        const float pc = fn_cos * bs->wi.z * kInvPi, pb = fn_guided * bs->pdf;
        const Spectrum li = pr.emitted / (pc + fn_light * pr.light_pdf + pb) + pr.reflected / (pc + pb);
        L += f * li * bs->wi.z;
      }
    }
    return L;
  });
}

} // namespace slf::cook::detail
