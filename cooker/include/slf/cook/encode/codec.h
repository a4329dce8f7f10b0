// SPDX-License-Identifier: Apache-2.0
// The codec interface: one small contract that CEOB, CPCA, SH and K-SVD implement, one file
// pair each under encode/codecs/, registered in codec_registry.cpp.
//
// A codec learns a dictionary for one cluster (train), encodes one HRDF against it
// (encode); its storage cost (byte_cost) is the format's. Decoding is the runtime's reference
// decoder (slf/decode/decode.h) on the EncodedPlane that encode_plane() assembles, so the cooker
// measures exactly what the runtime will reconstruct.
//
// Threading: codecs are stateless; train and encode may run concurrently on different
// clusters. Determinism: the same inputs and seed give bit-identical results.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "slf/core/encoded_plane.h"

namespace slf::cook {

struct CeobMemoUse; // ceob.h

// Parameters of one plane's encoding, with the paper's names (docs/codecs.md).
//
// Storage scale: orthonormal atoms are stored scaled so that coefficients come out in radiance
// units (an HRDF's RMS, not its Frobenius norm, which is sqrt(m1 m2) times larger): a constant
// HRDF of radiance L at 32 x 16 gets the coefficient L, not 22.6 L, so every radiance that fits
// fp16 gives coefficients that fit too (encoded_plane.h states the scale per method).
struct CodecParams {
  // k: exemplar pairs (CEOB), principal components (CPCA), dictionary atoms (K-SVD).
  std::uint32_t k = 16;
  // t: maximum non-zero coefficients per HRDF (CEOB, K-SVD); SH basis functions per HRDF.
  std::uint32_t t = 32;
  // epsilon: CEOB's greedy nullification stops at the sparsest set whose RMSE over the HRDF's
  // m1*m2 values is <= epsilon * peak; 0 keeps exactly t coefficients (or all non-zeros).
  double epsilon = 0.0;
  // Eq. 5's l, used to make epsilon absolute. Set by the caller (the scene's brightest light).
  double peak = 1.0;
  // CEOB: fraction of each cluster used for training, picked by K-Means++ seeding.
  double train_fraction = 0.5;
  // CEOB: training stops when ||M - round(M)||^2 / n_train < this (Section 4).
  double membership_tolerance = 1e-3;
  // CEOB: false skips annealing and encodes with the exemplar pairs' singular-basis start (a
  // preview: the editor shows it while the trained pairs are computed; ceob.h).
  bool anneal = true;
  // CEOB: encode a cluster's HRDFs less their mean where that measures better (ceob.h); false
  // is the paper's codec, with no mean.
  bool cluster_means = true;
  // K-SVD: the most training iterations; training stops earlier once an iteration gains less
  // than 1e-3 of the error (ksvd.h). 100 is well above the 25-45 the baked Figure 4 sphere's
  // clusters take.
  std::uint32_t ksvd_iterations = 100;
  // Whether coefficients will be stored at fp16 (encode_plane sets it from
  // EncodeOptions::round_to_fp16): CEOB then checks epsilon with the rounded values.
  bool storage_fp16 = false;
  // CEOB: where its annealing memo also keeps entries on disk, and what it counts (ceob.h,
  // CeobMemoUse; a cook shares one among its encodings). Null: memory only, uncounted. Not an
  // encoding parameter: it changes how fast, never what (no cache key reads it).
  std::shared_ptr<CeobMemoUse> ceob_memo{};
};

// The user's settings for one plane as a cook or a sweep states them (the paper's t, k and
// epsilon), before a method turns them into its CodecParams (Codec::resolve).
struct CodecRequest {
  std::optional<std::uint32_t> t; // coefficients per HRDF; unset: default_t (or less, see resolve)
  std::optional<std::uint32_t> k; // exemplar pairs / components / atoms; unset: the method's default
  std::uint32_t default_t = 32;   // the plane's default t (the paper: 32 for Y, 16 for Cb and Cr)
  double epsilon = 0.0;           // CEOB's error threshold; the other methods take none
};

// The HRDFs of one cluster, gathered contiguously (count x m1*m2, row-major).
struct HrdfSet {
  std::span<const float> values;
  int m1 = 0;
  int m2 = 0;
  std::size_t hrdf_size() const { return static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2); }
  std::size_t count() const { return hrdf_size() == 0 ? 0 : values.size() / hrdf_size(); }
  std::span<const float> hrdf(std::size_t i) const { return values.subspan(i * hrdf_size(), hrdf_size()); }
};

struct HrdfCode {
  std::uint16_t exemplar = 0; // CEOB only
  std::vector<Coefficient> coefficients;
};

// One cluster's dictionary as train() returns it: atoms(params) atoms in the EncodedPlane
// layout, ordered so that the first `useful` of them serve every HRDF of the cluster as well
// as all of them do (to storage precision, or within the error threshold). A cluster with
// fewer distinct HRDFs than k (an emitter, a black object) has useful < k; encode_plane keeps
// only as many atoms as the plane's clusters need (keep_atoms) and reports that k.
struct TrainedDictionary {
  std::vector<float> values;
  std::uint32_t useful = 0; // >= 1 for a non-empty dictionary
};

class Codec {
public:
  virtual ~Codec() = default;

  virtual Method method() const = 0;
  std::string_view name() const { return method_name(method()); }

  // Throws std::invalid_argument, naming the parameter, its value and the valid range, when
  // `params` do not suit this codec at m1 x m2.
  virtual void check(const CodecParams& params, int m1, int m2) const = 0;
  // What t and k mean for this method: its CodecParams for `request` (k, t, epsilon; the other
  // fields keep their defaults). The one statement of each method's parameter policy, shared
  // by slf-cook and slf-eval. Unchecked: check() says whether the result is valid.
  virtual CodecParams resolve(const CodecRequest& request) const = 0;
  // Whether HRDFs are clustered first (SH uses one global basis and ignores tau).
  virtual bool uses_clusters() const { return true; }
  // EncodedPlane::atoms for these parameters.
  virtual std::uint32_t atoms(const CodecParams& params) const = 0;
  // Learns one cluster's dictionary: dictionary_size(method(), m1, m2, atoms(params)) floats,
  // always finite, whatever the data (identical, constant, zero, rank-deficient HRDFs; one
  // HRDF; huge dynamic range). `cluster` holds at least one HRDF. Deterministic in `seed`.
  virtual TrainedDictionary train(const HrdfSet& cluster, const CodecParams& params, std::uint64_t seed) const = 0;
  // The first `count` atoms of a dictionary from train() with `params` (count <= its atoms),
  // in the layout of a dictionary of `count` atoms; encode() then takes params with k = count.
  virtual std::vector<float> keep_atoms(std::span<const float> dictionary, const CodecParams& params, int m1, int m2,
                                        std::uint32_t count) const = 0;
  // Encodes one HRDF (m1*m2 values) against a dictionary from train() with the same params.
  // Coefficients come out in LOD order. Throws std::invalid_argument on mismatched sizes.
  virtual HrdfCode encode(std::span<const float> dictionary, std::span<const float> hrdf,
                          const CodecParams& params, int m1, int m2) const = 0;
  // Bytes to store `plane`: exactly the sections the .slf writer stores for it, uncompressed
  // (format::stored_bytes: cluster map, exemplar ids, counts, LOD table, dictionary, values,
  // indices; docs/format.md). One definition for every method, so the rates the cooker
  // reports and the assets it writes can never disagree (slf_writer_test checks both).
  // Precondition: validate(plane) passed.
  std::size_t byte_cost(const EncodedPlane& plane) const;
};

} // namespace slf::cook
