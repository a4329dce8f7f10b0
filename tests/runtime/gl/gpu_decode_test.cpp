// SPDX-License-Identifier: Apache-2.0
// GPU versus CPU (STYLE.md 10): the shaders' decode includes, run in a compute shader over
// encoded planes of every method (real encodings of lobe HRDFs by the cooker's codecs, and
// random planes), agree with the C++ reference decoders — exactly at cell centres (where the
// textures' linear filtering returns the stored texel) and with the bilinear reference between
// them — within the tolerance stated per method.
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "cooker/test_data.h"
#include "gl_test_util.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/encode/encode_plane.h"
#include "slf/core/lod.h"
#include "slf/decode/decode.h"
#include "slf/gl/gpu_object.h"
#include "slf/gl/material.h"
#include "slf/math/concentric_map.h"
#include "slf/math/sh_basis.h"
#include "slf_layout.h"

namespace slf::gl {
namespace {

struct Sample {
  std::uint32_t hrdf;
  int plane;
  glm::vec2 square;
};

// Runs shaders/test/decode_test.comp over `samples` with `object` bound.
std::vector<float> gpu_decode(MaterialLibrary& lib, const GpuObject& object, const std::vector<Sample>& samples, int lod = 0) {
  auto program = lib.decode_test(object.method());
  EXPECT_TRUE(program) << (program ? "" : program.error());
  if (!program) return {};
  std::vector<glm::vec4> in;
  for (const Sample& s : samples) in.emplace_back(static_cast<float>(s.hrdf), static_cast<float>(s.plane), s.square);
  GLuint buffers[2];
  glCreateBuffers(2, buffers);
  glNamedBufferStorage(buffers[0], static_cast<GLsizeiptr>(in.size() * sizeof(glm::vec4)), in.data(), 0);
  glNamedBufferStorage(buffers[1], static_cast<GLsizeiptr>(samples.size() * sizeof(float)), nullptr, GL_MAP_READ_BIT);
  glUseProgram(program.value()->id());
  object.bind(lod);
  lib.bind_sh_table();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SLF_BINDING_TEST_IN, buffers[0]);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SLF_BINDING_TEST_OUT, buffers[1]);
  glUniform1ui(program.value()->uniform("slf_sample_count"), static_cast<GLuint>(samples.size()));
  glDispatchCompute(static_cast<GLuint>((samples.size() + 63) / 64), 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<float> out(samples.size());
  glGetNamedBufferSubData(buffers[1], 0, static_cast<GLsizeiptr>(out.size() * sizeof(float)), out.data());
  glDeleteBuffers(2, buffers);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  return out;
}

// The CPU reference between cell centres: bilinear interpolation of decode_sample over the
// four nearest cells (clamped at the edges), which is what linear texture filtering of the
// dictionaries computes for CEOB, CPCA and K-SVD; SH evaluates its series at the direction.
float cpu_decode(const EncodedPlane& e, std::size_t i, glm::vec2 square) {
  if (e.method == Method::sh) {
    std::vector<double> basis(e.atoms);
    sh_eval(square_to_hemisphere(square), basis);
    double sum = 0.0;
    for (std::uint64_t j = e.coefficient_offset[i]; j < e.coefficient_offset[i + 1]; ++j)
      sum += static_cast<double>(e.coefficients[j].value) * basis[e.coefficients[j].index];
    return static_cast<float>(sum);
  }
  const glm::vec2 c = square * glm::vec2(e.m1, e.m2) - 0.5f;
  const int a0 = static_cast<int>(std::floor(c.x)), b0 = static_cast<int>(std::floor(c.y));
  const float fa = c.x - static_cast<float>(a0), fb = c.y - static_cast<float>(b0);
  double sum = 0.0;
  for (int da = 0; da < 2; ++da)
    for (int db = 0; db < 2; ++db) {
      const int a = std::clamp(a0 + da, 0, e.m1 - 1), b = std::clamp(b0 + db, 0, e.m2 - 1);
      const float w = (da ? fa : 1.0f - fa) * (db ? fb : 1.0f - fb);
      sum += static_cast<double>(w) * decode_sample(e, i, a, b);
    }
  return static_cast<float>(sum);
}

SlfObject object_of(const EncodedPlane& e) {
  SlfObject o;
  o.name = std::string(method_name(e.method));
  o.placement.kind = PlacementKind::vertex;
  o.placement.vertex_count = e.n();
  for (SlfPlane& p : o.planes) p.encoded = e;
  return o;
}

// A real encoding: 40 lobe HRDFs of 16 x 8, 3 clusters, by the method's own codec at fp16.
EncodedPlane encoded_lobes(Method method) {
  const HrdfPlane plane = cook::testing::lobe_plane(40, 16, 8, 21);
  std::vector<std::uint32_t> ids(plane.n);
  for (std::size_t i = 0; i < plane.n; ++i) ids[i] = static_cast<std::uint32_t>(i % 3);
  const cook::Codec& codec = cook::codec_for(method);
  cook::CodecParams params = codec.resolve({.t = 8, .k = 8, .default_t = 8});
  params.peak = 4.0;
  params.ksvd_iterations = 3;
  return cook::encode_plane(plane, ids, codec, params);
}

double largest(const std::vector<float>& v) {
  double m = 0.0;
  for (float x : v) m = std::max(m, static_cast<double>(std::abs(x)));
  return m;
}

class GpuDecode : public ::testing::TestWithParam<Method> {};

// At the centre of every cell of every HRDF: the stored texels themselves, so the GPU and the
// reference agree to float rounding (relative to the plane's largest value: 2e-5 for the
// texture methods, 1e-4 for SH, whose basis the GPU evaluates in float and the C++ in double).
TEST_P(GpuDecode, CellCentresMatchTheReferenceDecoder) {
  SLF_REQUIRE_GL();
  const EncodedPlane e = encoded_lobes(GetParam());
  ASSERT_EQ(validate(e), "");
  auto prepared = prepare_object(object_of(e));
  ASSERT_TRUE(prepared) << prepared.error();
  auto gpu = GpuObject::create(prepared.value(), /*all_layers=*/true);
  ASSERT_TRUE(gpu) << gpu.error();
  std::vector<Sample> samples;
  std::vector<float> expected;
  for (std::uint32_t i = 0; i < e.n(); ++i)
    for (int a = 0; a < e.m1; ++a)
      for (int b = 0; b < e.m2; ++b) {
        samples.push_back({i, static_cast<int>(i % 3), {(a + 0.5f) / e.m1, (b + 0.5f) / e.m2}});
        expected.push_back(decode_sample(e, i, a, b));
      }
  MaterialLibrary lib;
  const std::vector<float> got = gpu_decode(lib, gpu.value(), samples);
  ASSERT_EQ(got.size(), expected.size());
  const double tolerance = (GetParam() == Method::sh ? 1e-4 : 2e-5) * largest(expected);
  int bad = 0;
  for (std::size_t k = 0; k < got.size() && bad < 5; ++k)
    if (!(std::abs(got[k] - expected[k]) <= tolerance)) {
      ADD_FAILURE() << "sample " << k << " (HRDF " << samples[k].hrdf << "): GPU " << got[k] << ", CPU " << expected[k];
      ++bad;
    }
}

// GPU decodes of `samples` between cell centres against the bilinear reference: GPUs filter
// with reduced precision (8-bit weights on many), hence the tolerance of 2e-3 of the largest.
void expect_filtered_decode(const GpuObject& gpu, const std::vector<Sample>& samples, const std::vector<float>& expected) {
  MaterialLibrary lib;
  const std::vector<float> got = gpu_decode(lib, gpu, samples);
  ASSERT_EQ(got.size(), expected.size());
  const double tolerance = 2e-3 * largest(expected);
  double worst = 0.0;
  for (std::size_t k = 0; k < got.size(); ++k) worst = std::max(worst, static_cast<double>(std::abs(got[k] - expected[k])));
  EXPECT_LE(worst, tolerance) << "largest |GPU - CPU| over " << got.size() << " samples";
}

// Between cell centres: the textures' linear filtering is the bilinear reference (the CEOB
// factors interpolate separably, which is bilinear in the HRDF). GPUs filter with reduced
// weight precision (8 fractional bits on common hardware), hence 2e-3 of the largest value.
TEST_P(GpuDecode, BetweenCellsMatchesTheBilinearReference) {
  SLF_REQUIRE_GL();
  const EncodedPlane e = encoded_lobes(GetParam());
  auto prepared = prepare_object(object_of(e));
  ASSERT_TRUE(prepared) << prepared.error();
  auto gpu = GpuObject::create(prepared.value(), true);
  ASSERT_TRUE(gpu) << gpu.error();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Sample> samples;
  std::vector<float> expected;
  for (int k = 0; k < 4000; ++k) {
    const auto i = static_cast<std::uint32_t>(k % e.n());
    const glm::vec2 square(u(rng), u(rng));
    samples.push_back({i, 0, square});
    expected.push_back(cpu_decode(e, i, square));
  }
  expect_filtered_decode(gpu.value(), samples, expected);
}

// LOD level l decodes exactly the first ceil(t / 2^l) coefficients: the reference decoder on
// truncate_to_lod's plane.
TEST_P(GpuDecode, LodLevelsDecodeTheirPrefix) {
  SLF_REQUIRE_GL();
  const EncodedPlane e = encoded_lobes(GetParam());
  auto prepared = prepare_object(object_of(e));
  ASSERT_TRUE(prepared) << prepared.error();
  auto gpu = GpuObject::create(prepared.value(), true);
  ASSERT_TRUE(gpu) << gpu.error();
  MaterialLibrary lib;
  for (int level : {1, 2, 3}) {
    const EncodedPlane cut = truncate_to_lod(e, lod_coefficients(lod_budget(e), level));
    std::vector<Sample> samples;
    std::vector<float> expected;
    for (std::uint32_t i = 0; i < e.n(); i += 3)
      for (int a = 0; a < e.m1; a += 3) {
        samples.push_back({i, 0, {(a + 0.5f) / e.m1, 0.5f / e.m2}});
        expected.push_back(decode_sample(cut, i, a, 0));
      }
    const std::vector<float> got = gpu_decode(lib, gpu.value(), samples, level);
    ASSERT_EQ(got.size(), expected.size());
    const double tolerance = (GetParam() == Method::sh ? 1e-4 : 2e-5) * std::max(largest(expected), 1e-6);
    for (std::size_t k = 0; k < got.size(); ++k)
      ASSERT_NEAR(got[k], expected[k], tolerance) << "level " << level << " sample " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, GpuDecode, ::testing::ValuesIn([] {
                           std::vector<Method> all;
                           for (const MethodTraits& t : method_table()) all.push_back(t.method);
                           return all;
                         }()),
                         [](const auto& info) { return std::string(method_name(info.param)); });

// Random planes straight through the layout (no codec): arbitrary fp16 dictionaries and
// coefficients at the largest resolution the GPU layout holds for CEOB indices on an axis (up
// to 256) and the largest cluster and exemplar ids used, so every bit of the packing is
// exercised.
TEST(GpuDecodeRandom, RandomCeobPlanesMatch) {
  SLF_REQUIRE_GL();
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const auto h = [&] { return glm::unpackHalf1x16(glm::packHalf1x16(u(rng))); };
  EncodedPlane e;
  e.method = Method::ceob;
  e.m1 = 4;
  e.m2 = 256;
  e.atoms = 3;
  const std::size_t clusters = 5, n = 30;
  const std::size_t dict = dictionary_size(Method::ceob, e.m1, e.m2, e.atoms);
  for (std::size_t c = 0; c <= clusters; ++c) e.dictionary_offset.push_back(c * dict);
  for (std::size_t j = 0; j < clusters * dict; ++j) e.dictionary.push_back(h());
  e.coefficient_offset.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    e.cluster_of.push_back(static_cast<std::uint32_t>(i % clusters));
    e.exemplar_of.push_back(static_cast<std::uint16_t>(i % e.atoms));
    for (std::size_t j = 0; j < 1 + i % 7; ++j)
      e.coefficients.push_back({ceob_index(static_cast<std::uint32_t>(rng() % 4), static_cast<std::uint32_t>(rng() % 256)), h()});
    e.coefficient_offset.push_back(e.coefficients.size());
  }
  ASSERT_EQ(validate(e), "");
  auto prepared = prepare_object(object_of(e));
  ASSERT_TRUE(prepared) << prepared.error();
  auto gpu = GpuObject::create(prepared.value(), true);
  ASSERT_TRUE(gpu) << gpu.error();
  std::vector<Sample> samples;
  std::vector<float> expected;
  for (std::uint32_t i = 0; i < n; ++i)
    for (int a = 0; a < e.m1; ++a)
      for (int b = 0; b < e.m2; b += 5) {
        samples.push_back({i, 1, {(a + 0.5f) / e.m1, (b + 0.5f) / e.m2}});
        expected.push_back(decode_sample(e, i, a, b));
      }
  MaterialLibrary lib;
  const std::vector<float> got = gpu_decode(lib, gpu.value(), samples);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t k = 0; k < got.size(); ++k) ASSERT_NEAR(got[k], expected[k], 2e-5 * 8) << "sample " << k;
}

// CEOB cluster means between cell centres, for both shapes of texture A (gpu_object.cpp): m1 >
// m2, where a mean's padding columns must filter as a clamp to edge, and m2 > m1, where U's
// columns are padded. Random fp16 means and pairs, random points of the square: the bilinear
// reference, to the filtering precision the lobe test allows.
TEST(GpuDecodeRandom, CeobClusterMeansFilterLikeTheReference) {
  SLF_REQUIRE_GL();
  for (const auto [m1, m2] : {std::pair{8, 4}, std::pair{4, 8}}) {
    SCOPED_TRACE(fmt::format("{}x{}", m1, m2));
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), square(0.0f, 1.0f);
    const auto h = [&] { return glm::unpackHalf1x16(glm::packHalf1x16(u(rng))); };
    EncodedPlane e;
    e.method = Method::ceob;
    e.m1 = m1;
    e.m2 = m2;
    e.atoms = 2;
    const std::size_t clusters = 3, n = 12;
    const std::size_t dict = dictionary_size(Method::ceob, m1, m2, e.atoms);
    for (std::size_t c = 0; c <= clusters; ++c) e.dictionary_offset.push_back(c * dict);
    for (std::size_t j = 0; j < clusters * dict; ++j) e.dictionary.push_back(h());
    e.coefficient_offset.push_back(0);
    for (std::size_t i = 0; i < n; ++i) {
      e.cluster_of.push_back(static_cast<std::uint32_t>(i % clusters));
      e.exemplar_of.push_back(static_cast<std::uint16_t>(i % e.atoms));
      for (std::size_t j = 0; j < i % 3; ++j) // HRDFs 0, 3, ... are their mean alone
        e.coefficients.push_back({ceob_index(static_cast<std::uint32_t>(rng() % m1), static_cast<std::uint32_t>(rng() % m2)), h()});
      e.coefficient_offset.push_back(e.coefficients.size());
    }
    ASSERT_EQ(validate(e), "");
    ASSERT_TRUE(has_cluster_means(e));
    auto prepared = prepare_object(object_of(e));
    ASSERT_TRUE(prepared) << prepared.error();
    auto gpu = GpuObject::create(prepared.value(), true);
    ASSERT_TRUE(gpu) << gpu.error();
    std::vector<Sample> samples;
    std::vector<float> expected;
    for (int k = 0; k < 2000; ++k) {
      const auto i = static_cast<std::uint32_t>(k % n);
      // A tenth of the points on the square's edges, where filtering leaves the stored columns.
      glm::vec2 at(square(rng), square(rng));
      if (k % 10 == 0) at.y = k % 20 == 0 ? 0.0f : 1.0f;
      samples.push_back({i, 0, at});
      expected.push_back(cpu_decode(e, i, at));
    }
    expect_filtered_decode(gpu.value(), samples, expected);
  }
}

// The GPU layout's limits are errors naming the object and plane, not crashes.
TEST(GpuLayout, RefusesWhatItCannotHold) {
  EncodedPlane e;
  e.method = Method::ceob;
  e.m1 = 512;
  e.m2 = 4;
  e.atoms = 1;
  e.cluster_of = {0};
  e.exemplar_of = {0};
  e.dictionary_offset = {0, dictionary_size(Method::ceob, 512, 4, 1)};
  e.dictionary.assign(e.dictionary_offset[1], 0.0f);
  e.coefficient_offset = {0, 0};
  ASSERT_EQ(validate(e), "");
  SlfObject o = object_of(e);
  o.name = "Huge";
  auto prepared = prepare_object(o);
  ASSERT_FALSE(prepared);
  EXPECT_NE(prepared.error().find("object 'Huge' plane Y: 512x4 directions"), std::string::npos) << prepared.error();
  o.placement = {};
  o.placement.kind = PlacementKind::texel_grid;
  o.placement.width = o.placement.height = 4;
  auto no_lookup = prepare_object(o);
  ASSERT_FALSE(no_lookup);
  EXPECT_NE(no_lookup.error().find("without a sample lookup"), std::string::npos) << no_lookup.error();
}

} // namespace
} // namespace slf::gl
