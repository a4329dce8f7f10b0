// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/encode_plane.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "slf/cook/common/random.h"

namespace slf::cook {
namespace {

float to_fp16(float v) { return glm::unpackHalf1x16(glm::packHalf1x16(v)); }

// A codec that returns a NaN or an infinity is a bug in the cooker, never the user's data:
// say which stage and cluster produced it (encode_object adds the plane, the cook the object).
void require_finite(std::span<const float> values, const Codec& codec, const char* stage, std::size_t cluster,
                    const char* what) {
  for (std::size_t j = 0; j < values.size(); ++j)
    if (!std::isfinite(values[j]))
      throw std::logic_error(fmt::format("{} {} produced {} value {} = {} in cluster {} (a bug in the cooker)",
                                         codec.name(), stage, what, j, values[j], cluster));
}

// Rounds values to fp16. Radiance beyond 65504 has no fp16 representation: that is an error
// for the caller to see (scale the scene's units), never a silent clamp.
void round_values_to_fp16(std::vector<float>& values, const char* what, std::size_t cluster) {
  for (std::size_t j = 0; j < values.size(); ++j) {
    const float v = values[j];
    values[j] = to_fp16(v);
    if (!std::isfinite(values[j]))
      throw std::runtime_error(
          fmt::format("cluster {} {} value {} = {} is outside the fp16 range (|x| <= 65504)", cluster, what, j, v));
  }
}

} // namespace

EncodedPlane encode_plane(const HrdfPlane& plane, std::span<const std::uint32_t> cluster_of, const Codec& codec,
                          const CodecParams& requested, const EncodeOptions& options) {
  codec.check(requested, plane.m1, plane.m2);
  CodecParams params = requested;
  params.storage_fp16 = options.round_to_fp16;
  const std::size_t n = plane.n;
  if (n == 0) throw std::invalid_argument("encode: the plane holds no HRDFs");
  if (plane.values.size() != n * plane.hrdf_size())
    throw std::invalid_argument(fmt::format("encode: plane holds {} values, expected {} HRDFs x {}",
                                            plane.values.size(), n, plane.hrdf_size()));

  EncodedPlane out;
  out.method = codec.method();
  out.m1 = plane.m1;
  out.m2 = plane.m2;
  if (codec.uses_clusters()) {
    if (cluster_of.size() != n)
      throw std::invalid_argument(fmt::format("encode: {} cluster ids for {} HRDFs", cluster_of.size(), n));
    out.cluster_of.assign(cluster_of.begin(), cluster_of.end());
  } else {
    out.cluster_of.assign(n, 0);
  }
  const std::size_t clusters = *std::max_element(out.cluster_of.begin(), out.cluster_of.end()) + std::size_t{1};
  std::vector<std::vector<std::size_t>> members(clusters);
  for (std::size_t i = 0; i < n; ++i) members[out.cluster_of[i]].push_back(i);
  for (std::size_t c = 0; c < clusters; ++c)
    if (members[c].empty()) throw std::invalid_argument(fmt::format("encode: cluster {} has no HRDFs", c));

  const std::size_t m = plane.hrdf_size();
  std::vector<std::vector<float>> gathered(clusters);
  std::vector<TrainedDictionary> trained(clusters);
  std::vector<HrdfCode> codes(n);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  // Each cluster trains with its own seed and writes only its own slots, so the result is the
  // same however TBB schedules the work.
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, clusters, [&](std::size_t c) {
      gathered[c].resize(members[c].size() * m);
      for (std::size_t k = 0; k < members[c].size(); ++k) {
        const auto h = plane.hrdf(members[c][k]);
        std::copy(h.begin(), h.end(), gathered[c].begin() + static_cast<std::ptrdiff_t>(k * m));
      }
      trained[c] = codec.train(HrdfSet{gathered[c], plane.m1, plane.m2}, params, derive_seed(options.seed, c));
      require_finite(trained[c].values, codec, "training", c, "dictionary");
    });
  });
  // The plane stores as many atoms per cluster as its most demanding cluster uses: an object
  // of near-constant HRDFs (an emitter) keeps one exemplar, not k (Codec::train).
  const std::uint32_t requested_atoms = codec.atoms(params);
  std::uint32_t kept = 1;
  for (const TrainedDictionary& t : trained) kept = std::max(kept, std::min(t.useful, requested_atoms));
  CodecParams encode_params = params;
  if (kept < requested_atoms) {
    encode_params.k = kept;
    for (TrainedDictionary& t : trained) t.values = codec.keep_atoms(t.values, params, plane.m1, plane.m2, kept);
  }
  std::vector<std::vector<float>> dictionaries(clusters);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, clusters, [&](std::size_t c) {
      dictionaries[c] = std::move(trained[c].values);
      // Encode against the dictionary the runtime will decode with, so the coefficients
      // absorb the dictionary's rounding.
      if (options.round_to_fp16) round_values_to_fp16(dictionaries[c], "dictionary", c);
      const HrdfSet set{gathered[c], plane.m1, plane.m2};
      tbb::parallel_for(std::size_t{0}, members[c].size(), [&](std::size_t k) {
        HrdfCode& code = codes[members[c][k]];
        code = codec.encode(dictionaries[c], set.hrdf(k), encode_params, plane.m1, plane.m2);
        for (const Coefficient& coefficient : code.coefficients)
          if (!std::isfinite(coefficient.value))
            throw std::logic_error(fmt::format("{} encoding produced coefficient {} for HRDF {} in cluster {} (a bug in the cooker)",
                                               codec.name(), coefficient.value, members[c][k], c));
      });
    });
  });
  out.atoms = codec.atoms(encode_params);

  out.dictionary_offset.reserve(clusters + 1);
  out.dictionary_offset.push_back(0);
  for (const auto& d : dictionaries) {
    out.dictionary.insert(out.dictionary.end(), d.begin(), d.end());
    out.dictionary_offset.push_back(out.dictionary.size());
  }
  out.coefficient_offset.reserve(n + 1);
  out.coefficient_offset.push_back(0);
  if (out.method == Method::ceob) out.exemplar_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (out.method == Method::ceob) out.exemplar_of[i] = codes[i].exemplar;
    out.coefficients.insert(out.coefficients.end(), codes[i].coefficients.begin(), codes[i].coefficients.end());
    out.coefficient_offset.push_back(out.coefficients.size());
  }
  if (options.round_to_fp16) round_to_fp16(out);
  return out;
}

namespace {
std::size_t hrdf_of_coefficient(const EncodedPlane& plane, std::size_t j) {
  const auto it = std::upper_bound(plane.coefficient_offset.begin(), plane.coefficient_offset.end(), j);
  return static_cast<std::size_t>(it - plane.coefficient_offset.begin()) - 1;
}
} // namespace

void round_to_fp16(EncodedPlane& plane) {
  for (std::size_t c = 0; c < plane.clusters(); ++c) {
    const auto begin = static_cast<std::ptrdiff_t>(plane.dictionary_offset[c]);
    const auto end = static_cast<std::ptrdiff_t>(plane.dictionary_offset[c + 1]);
    std::vector<float> values(plane.dictionary.begin() + begin, plane.dictionary.begin() + end);
    round_values_to_fp16(values, "dictionary", c);
    std::copy(values.begin(), values.end(), plane.dictionary.begin() + begin);
  }
  for (std::size_t j = 0; j < plane.coefficients.size(); ++j) {
    const float v = plane.coefficients[j].value;
    plane.coefficients[j].value = to_fp16(v);
    if (!std::isfinite(plane.coefficients[j].value))
      throw std::runtime_error(fmt::format("coefficient {} = {} (HRDF {}, cluster {}) is outside the fp16 range (|x| <= 65504)",
                                           j, v, hrdf_of_coefficient(plane, j), plane.cluster_of[hrdf_of_coefficient(plane, j)]));
  }
}

} // namespace slf::cook
