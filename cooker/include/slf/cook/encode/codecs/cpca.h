// SPDX-License-Identifier: Apache-2.0
// Clustered PCA (the paper, Section 3; Sloan et al. 2003, Miandji et al. 2011): each cluster
// is the mean HRDF plus k principal directions; an HRDF is stored as its k projections.
//
// The principal directions are the leading eigenvectors of the smaller Gram matrix (Eigen's
// symmetric eigensolver): F F^T (nc x nc) when a cluster has fewer HRDFs than values
// (nc < m1*m2, the case Miandji et al. 2011 make robust), else F^T F. Components beyond the
// cluster's rank are completed to an orthonormal set, so V always has orthonormal columns.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "slf/cook/encode/codec.h"

namespace slf::cook {

const Codec& cpca_codec();

// The cluster's mean and k orthonormal components in the EncodedPlane CPCA layout (m mean
// values, then sqrt(m) V as m x k row-major: the storage scale of codec.h), plus the eigenvalues (squared singular values of the
// centred data) found for each component, largest first.
struct CpcaModel {
  std::vector<float> dictionary;
  std::vector<double> eigenvalues;
};
CpcaModel train_cpca(const HrdfSet& cluster, std::uint32_t k, std::uint64_t seed);

} // namespace slf::cook
