// SPDX-License-Identifier: Apache-2.0
// Every registered codec on the clusters real scenes produce and textbook data never does:
// emitters (identical, constant HRDFs), black objects and chroma planes under white light
// (all zeros), rank-1 and repeated HRDFs (fewer distinct HRDFs than k), one-HRDF clusters,
// huge dynamic range and denormals. Each must give a valid (finite) encoding whose
// reconstruction is at least as good as the trivial one (decoding zeros), and the ones that
// can represent the data exactly (identical or constant HRDFs) must do so.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cooker/test_data.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/encode/encode_plane.h"
#include "slf/cook/measure/metrics.h"
#include "slf/cook/common/random.h"
#include "slf/decode/decode.h"

namespace slf::cook {
namespace {

using testing::lobe_plane;

// Two resolutions: 16 x 8, and the paper's 32 x 16, where Eigen's divide-and-conquer SVD
// (no longer used) lost orthogonality on rank-deficient clusters.
struct Resolution {
  int m1, m2;
};
constexpr Resolution kResolutions[] = {{16, 8}, {32, 16}};

struct Case {
  std::string name;
  HrdfPlane plane;
  // The tightest reconstruction every codec must reach, as a fraction of the plane's energy
  // (1 = the trivial all-zero reconstruction; fp16 storage bounds how close to 0 it gets).
  double max_relative_error = 1.0;
  // Distinct HRDFs in the case (0: as many as HRDFs) and their largest rank: a codec is held
  // to max_relative_error only where it has the capacity to be exact (enough exemplars,
  // components or atoms, and coefficients for the rank); otherwise to the trivial bound.
  std::size_t distinct = 0;
  std::uint32_t rank = 0; // 0: full (m2)
  // Whether SH (a fixed analytic basis) is held to max_relative_error: it fits constants
  // exactly, not arbitrary repeated HRDFs.
  bool sh_exact = false;
};

// Whether `method` with k and t can reconstruct the case exactly (up to fp16 storage).
bool can_be_exact(const Case& c, Method method, std::uint32_t k, std::uint32_t t) {
  if (c.distinct == 0) return false;
  switch (method) {
  case Method::ceob: return k >= c.distinct && t >= (c.rank ? c.rank : static_cast<std::uint32_t>(c.plane.m2));
  case Method::cpca: return k + 1 >= c.distinct;
  case Method::ksvd: return k >= c.distinct && t >= 1;
  case Method::sh: return c.sh_exact;
  }
  return false;
}

HrdfPlane repeated(const HrdfPlane& source, std::size_t distinct, std::size_t n) {
  HrdfPlane p(n, source.m1, source.m2);
  for (std::size_t i = 0; i < n; ++i) {
    const auto h = source.hrdf(i % distinct);
    std::copy(h.begin(), h.end(), p.hrdf(i).begin());
  }
  return p;
}

std::vector<Case> cases(Resolution res) {
  const int kM1 = res.m1, kM2 = res.m2;
  std::vector<Case> out;
  const HrdfPlane lobes = lobe_plane(8, kM1, kM2, 5);
  {
    out.push_back({"AllIdentical", repeated(lobes, 1, 24), 1e-5, 1});
  }
  {
    HrdfPlane p(24, kM1, kM2);
    for (std::size_t i = 0; i < p.n; ++i)
      for (float& v : p.hrdf(i)) v = 50.0f; // an emitter: the same constant everywhere
    out.push_back({"ConstantEmitter", p, 1e-5, 1, 1, true});
  }
  {
    HrdfPlane p(24, kM1, kM2);
    for (std::size_t i = 0; i < p.n; ++i)
      for (float& v : p.hrdf(i)) v = 0.5f + 0.25f * static_cast<float>(i % 5); // constants, five levels
    out.push_back({"ConstantLevels", p, 1e-5, 5, 1, true});
  }
  {
    out.push_back({"AllZero", HrdfPlane(24, kM1, kM2), 0.0, 1, 1, true});
  }
  {
    HrdfPlane p(24, kM1, kM2);
    Rng rng(9);
    for (std::size_t i = 0; i < p.n; ++i) {
      std::vector<double> a(kM1), b(kM2);
      for (double& x : a) x = rng.uniform();
      for (double& x : b) x = rng.uniform();
      for (int r = 0; r < kM1; ++r)
        for (int c = 0; c < kM2; ++c) p.at(i, r, c) = static_cast<float>(a[r] * b[c]);
    }
    out.push_back({"RankOne", p});
  }
  {
    out.push_back({"TwoDistinctHrdfs", repeated(lobes, 2, 24), 1e-5, 2});
  }
  {
    out.push_back({"OneHrdf", repeated(lobes, 1, 1), 1e-5, 1});
  }
  {
    HrdfPlane p = lobe_plane(24, kM1, kM2, 6);
    for (std::size_t i = 0; i < p.n; ++i)
      for (float& v : p.hrdf(i)) v *= (i % 2 == 0) ? 1e-6f : 1e4f; // 1e-6 next to 1e4 (fp16 max 65504)
    out.push_back({"HugeDynamicRange", p});
  }
  {
    HrdfPlane p = lobe_plane(24, kM1, kM2, 7);
    for (float& v : p.values) v *= std::numeric_limits<float>::denorm_min() * 64.0f;
    out.push_back({"Denormals", p});
  }
  {
    HrdfPlane p = repeated(lobes, 1, 24);
    Rng rng(11);
    for (float& v : p.values) v += static_cast<float>(1e-4 * rng.normal()); // nearly identical
    out.push_back({"NearlyIdentical", p});
  }
  return out;
}

struct Param {
  Method method;
  std::size_t resolution;
  std::size_t case_index;
  const Case& data() const {
    static const std::vector<Case> all[] = {cases(kResolutions[0]), cases(kResolutions[1])};
    return all[resolution][case_index];
  }
  std::string name() const {
    const Resolution r = kResolutions[resolution];
    return std::string(method_name(method)) + "_" + data().name + "_" + std::to_string(r.m1) + "x" + std::to_string(r.m2);
  }
};

class DegenerateCluster : public ::testing::TestWithParam<Param> {};

double energy(const HrdfPlane& p) {
  double e = 0.0;
  for (float v : p.values) e += static_cast<double>(v) * v;
  return e;
}

TEST_P(DegenerateCluster, FiniteValidAndNoWorseThanTrivial) {
  const Case& c = GetParam().data();
  const Codec& codec = codec_for(GetParam().method);
  for (std::uint32_t k : {1u, 2u, 4u, 8u}) {
    CodecParams params{.k = k, .t = 8, .epsilon = 0.0, .peak = 50.0, .ksvd_iterations = 4};
    if (GetParam().method == Method::ksvd) params.t = std::min(params.t, k);
    SCOPED_TRACE("k = " + std::to_string(k) + ", t = " + std::to_string(params.t));
    // Two clusters, one of them a single HRDF, whatever the case.
    std::vector<std::uint32_t> ids(c.plane.n, 0);
    if (c.plane.n > 1) ids.back() = 1;
    EncodedPlane e;
    ASSERT_NO_THROW(e = encode_plane(c.plane, ids, codec, params));
    ASSERT_EQ(validate(e), "");
    const PlaneMetrics m = compare_encoded(c.plane, e, params.peak);
    ASSERT_TRUE(std::isfinite(m.sum_squared_error));
    const double total = energy(c.plane);
    const double bound = can_be_exact(c, GetParam().method, k, params.t) ? c.max_relative_error : 1.0;
    // fp16 storage rounds values by up to 2^-11 relatively: allow that much above the bound.
    EXPECT_LE(m.sum_squared_error, bound * total + 1e-6 * total) << codec.name() << " on " << c.name;
  }
}

std::vector<Param> all_params() {
  std::vector<Param> out;
  for (const Codec* codec : all_codecs())
    for (std::size_t r = 0; r < std::size(kResolutions); ++r)
      for (std::size_t i = 0; i < cases(kResolutions[r]).size(); ++i) out.push_back({codec->method(), r, i});
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllCodecs, DegenerateCluster, ::testing::ValuesIn(all_params()),
                         [](const auto& info) { return info.param.name(); });

} // namespace
} // namespace slf::cook
