// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/encode_plane.h"

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "slf/cook/encode/codecs/ceob.h"
#include "slf/cook/encode/codecs/cpca.h"
#include "slf/cook/encode/codecs/sh.h"
#include "cooker/test_data.h"

namespace slf::cook {
namespace {

using testing::lobe_plane;

TEST(EncodePlane, RejectsMismatchedClusterIds) {
  const HrdfPlane p = lobe_plane(10, 8, 4, 1);
  const std::vector<std::uint32_t> ids(9, 0);
  try {
    encode_plane(p, ids, cpca_codec(), {.k = 2});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("9 cluster ids for 10 HRDFs"), std::string::npos) << e.what();
  }
}

TEST(EncodePlane, RejectsAnEmptyCluster) {
  const HrdfPlane p = lobe_plane(4, 8, 4, 1);
  const std::vector<std::uint32_t> ids{0, 2, 2, 0};
  EXPECT_THROW(encode_plane(p, ids, cpca_codec(), {.k = 2}), std::invalid_argument);
}

TEST(EncodePlane, RejectsBadParametersBeforeWork) {
  const HrdfPlane p = lobe_plane(4, 8, 4, 1);
  const std::vector<std::uint32_t> ids(4, 0);
  EXPECT_THROW(encode_plane(p, ids, ceob_codec(), {.k = 2, .t = 0}), std::invalid_argument);
}

TEST(EncodePlane, UnclusteredCodecsUseOneCluster) {
  const HrdfPlane p = lobe_plane(12, 8, 4, 2);
  std::vector<std::uint32_t> ids(12);
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::uint32_t>(i % 3);
  const EncodedPlane e = encode_plane(p, ids, sh_codec(), {.t = 4});
  EXPECT_EQ(e.clusters(), 1u);
  for (auto c : e.cluster_of) EXPECT_EQ(c, 0u);
}

TEST(EncodePlane, StoresValuesAtHalfPrecision) {
  const HrdfPlane p = lobe_plane(12, 8, 4, 3);
  const std::vector<std::uint32_t> ids(12, 0);
  const EncodedPlane e = encode_plane(p, ids, cpca_codec(), {.k = 3});
  const auto is_half = [](float v) { return glm::unpackHalf1x16(glm::packHalf1x16(v)) == v; };
  for (float v : e.dictionary) EXPECT_TRUE(is_half(v)) << v;
  for (const Coefficient& c : e.coefficients) EXPECT_TRUE(is_half(c.value)) << c.value;
  EncodedPlane again = e;
  round_to_fp16(again);
  EXPECT_EQ(again.dictionary, e.dictionary);
}

} // namespace
} // namespace slf::cook
