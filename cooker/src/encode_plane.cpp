#include "slf/cook/encode_plane.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "slf/cook/random.h"

namespace slf::cook {
namespace {

float to_fp16(float v) { return glm::unpackHalf1x16(glm::packHalf1x16(v)); }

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
  out.atoms = codec.atoms(params);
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
  std::vector<std::vector<float>> dictionaries(clusters);
  std::vector<HrdfCode> codes(n);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    // Each cluster trains with its own seed and writes only its own slots, so the result is
    // the same however TBB schedules the work.
    tbb::parallel_for(std::size_t{0}, clusters, [&](std::size_t c) {
      std::vector<float> gathered(members[c].size() * m);
      for (std::size_t k = 0; k < members[c].size(); ++k) {
        const auto h = plane.hrdf(members[c][k]);
        std::copy(h.begin(), h.end(), gathered.begin() + static_cast<std::ptrdiff_t>(k * m));
      }
      const HrdfSet set{gathered, plane.m1, plane.m2};
      dictionaries[c] = codec.train(set, params, derive_seed(options.seed, c));
      // Encode against the dictionary the runtime will decode with, so the coefficients
      // absorb the dictionary's rounding.
      if (options.round_to_fp16) round_values_to_fp16(dictionaries[c], "dictionary", c);
      tbb::parallel_for(std::size_t{0}, members[c].size(), [&](std::size_t k) {
        codes[members[c][k]] = codec.encode(dictionaries[c], set.hrdf(k), params, plane.m1, plane.m2);
      });
    });
  });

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
      throw std::runtime_error(fmt::format("coefficient {} = {} is outside the fp16 range (|x| <= 65504)", j, v));
  }
}

} // namespace slf::cook
