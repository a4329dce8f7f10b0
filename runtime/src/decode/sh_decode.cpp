// SPDX-License-Identifier: Apache-2.0
// SH reference decoder. based on: Sloan et al. 2003: the HRDF is a real SH series evaluated
// at the cell's centre direction (the direction the codec fitted it at).
#include <array>
#include <cstddef>
#include <vector>

#include "method_decoders.h"
#include "slf/math/concentric_map.h"
#include "slf/math/sh_basis.h"

namespace slf::detail {

float sh_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2) {
  std::array<double, (kShMaxBand + 1) * (kShMaxBand + 1)> basis;
  sh_eval(cell_direction(p.m1, p.m2, xi1, xi2), std::span(basis.data(), p.atoms));
  double sum = 0.0;
  for (std::uint64_t j = p.coefficient_offset[i]; j < p.coefficient_offset[i + 1]; ++j)
    sum += static_cast<double>(p.coefficients[j].value) * basis[p.coefficients[j].index];
  return static_cast<float>(sum);
}

namespace {

// The basis at every cell centre of an m1 x m2 grid, atoms functions each: what every HRDF of a
// plane evaluates, so a whole-HRDF decode (the cooker measures every HRDF at every LOD level)
// computes it once per thread and grid instead of once per sample. Same values, same sums in
// the same order: the result is bit-identical to sh_decode_sample's.
const std::vector<double>& basis_table(int m1, int m2, std::uint32_t atoms) {
  struct Table {
    int m1 = 0, m2 = 0;
    std::uint32_t atoms = 0;
    std::vector<double> values; // (r * m2 + c) * atoms + j
  };
  // A few grids at once: an object's RGB is decoded plane by plane, HRDF by HRDF, and Y and
  // chroma differ in atoms (and in grid when chroma is subsampled).
  thread_local std::vector<Table> tables;
  for (const Table& t : tables)
    if (t.m1 == m1 && t.m2 == m2 && t.atoms == atoms) return t.values;
  if (tables.size() >= 8) tables.erase(tables.begin());
  Table& t = tables.emplace_back(Table{m1, m2, atoms, {}});
  t.values.assign(static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2) * atoms, 0.0);
  for (int r = 0; r < m1; ++r)
    for (int c = 0; c < m2; ++c)
      sh_eval(cell_direction(m1, m2, r, c), std::span(t.values.data() + static_cast<std::size_t>(r * m2 + c) * atoms, atoms));
  return t.values;
}

} // namespace

void sh_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out) {
  const std::vector<double>& basis = basis_table(p.m1, p.m2, p.atoms);
  for (std::size_t cell = 0; cell < static_cast<std::size_t>(p.m1) * static_cast<std::size_t>(p.m2); ++cell) {
    const double* b = basis.data() + cell * p.atoms;
    double sum = 0.0;
    for (std::uint64_t j = p.coefficient_offset[i]; j < p.coefficient_offset[i + 1]; ++j)
      sum += static_cast<double>(p.coefficients[j].value) * b[p.coefficients[j].index];
    out[cell] = static_cast<float>(sum);
  }
}

} // namespace slf::detail
