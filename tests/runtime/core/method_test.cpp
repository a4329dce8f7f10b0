// SPDX-License-Identifier: Apache-2.0
// The method table (core/method.h): one row per Method, in order, and consistent with what the
// layout validator, the format and the decoders expect of each method.
#include "slf/core/method.h"

#include <string>

#include <gtest/gtest.h>

#include "slf/core/encoded_plane.h"

namespace slf {
namespace {

TEST(MethodTable, HasOneRowPerMethodInOrder) {
  const auto table = method_table();
  ASSERT_EQ(table.size(), static_cast<std::size_t>(kMethodCount));
  for (int m = 0; m < kMethodCount; ++m) {
    const MethodTraits& t = table[static_cast<std::size_t>(m)];
    EXPECT_EQ(t.method, static_cast<Method>(m));
    EXPECT_EQ(&method_traits(t.method), &t);
    EXPECT_EQ(find_method(t.name), &t);
    EXPECT_EQ(method_name(t.method), t.name);
    EXPECT_NE(method_names().find(t.name), std::string_view::npos);
    EXPECT_NE(t.dictionary_floats, nullptr);
    EXPECT_NE(t.decode_sample, nullptr);
    EXPECT_NE(t.decode_hrdf, nullptr);
    EXPECT_GE(t.max_atoms, 1u);
  }
  EXPECT_EQ(find_method("jpeg"), nullptr);
  EXPECT_EQ(method_names(), "ceob, cpca, sh, ksvd");
}

// The rows state what the format and the paper say of each method.
TEST(MethodTable, RowsMatchThePaperAndTheFormat) {
  EXPECT_TRUE(method_traits(Method::ceob).has_exemplars);
  EXPECT_EQ(method_traits(Method::ceob).index, IndexScheme::position);
  EXPECT_EQ(method_traits(Method::ceob).max_atoms, 65536u); // 16-bit exemplar ids
  EXPECT_FALSE(method_traits(Method::sh).clustered);
  EXPECT_EQ(method_traits(Method::sh).max_atoms, 256u); // bands 0..15
  // Dictionary sizes (encoded_plane.h): CEOB k (m1^2 + m2^2), CPCA m (k + 1), K-SVD m k, SH 0.
  EXPECT_EQ(dictionary_size(Method::ceob, 32, 16, 4), 512u + 4u * (32 * 32 + 16 * 16));
  EXPECT_EQ(dictionary_size(Method::cpca, 32, 16, 4), 512u * 5);
  EXPECT_EQ(dictionary_size(Method::ksvd, 32, 16, 4), 512u * 4);
  EXPECT_EQ(dictionary_size(Method::sh, 32, 16, 4), 0u);
}

} // namespace
} // namespace slf
