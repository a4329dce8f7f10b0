// SPDX-License-Identifier: Apache-2.0
#include "slf/core/raw_slf.h"

#include "slf/math/ycbcr.h"

namespace slf {

glm::vec3 RawSlf::rgb(std::size_t i, int xi1, int xi2) const {
  return ycbcr_to_rgb({planes[0].at(i, xi1, xi2), planes[1].at(i, xi1, xi2), planes[2].at(i, xi1, xi2)});
}

RawSlf make_raw_slf(std::size_t n, int m1, int m2) {
  RawSlf s;
  s.m1 = m1;
  s.m2 = m2;
  s.n = n;
  for (auto& p : s.planes) p = HrdfPlane(n, m1, m2);
  return s;
}

} // namespace slf
