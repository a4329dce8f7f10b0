// SPDX-License-Identifier: Apache-2.0
// Reads an .slf and decodes the first HRDF of every object's luminance plane with the
// reference decoder: what an engine's loader does before it uploads anything.
#include <cmath>
#include <cstdio>
#include <vector>

#include "slf/core/version.h"
#include "slf/decode/decode.h"
#include "slf/format/slf_reader.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: decode_sample <asset.slf>\n");
    return 2;
  }
  const auto asset = slf::load_asset(argv[1]);
  if (!asset) {
    std::fprintf(stderr, "decode_sample: %s\n", asset.error().message().c_str());
    return 1;
  }
  std::printf("slfkit %.*s: %zu objects\n", static_cast<int>(slf::kVersion.size()), slf::kVersion.data(),
              asset.value().objects.size());
  if (asset.value().objects.empty()) return 1;
  for (const slf::SlfObject& object : asset.value().objects) {
    const slf::EncodedPlane& y = object.planes[0].encoded;
    std::vector<float> hrdf(y.hrdf_size());
    slf::decode_hrdf(y, 0, hrdf);
    double sum = 0.0;
    for (float v : hrdf) {
      if (!std::isfinite(v)) {
        std::fprintf(stderr, "decode_sample: %s: non-finite value\n", object.name.c_str());
        return 1;
      }
      sum += v;
    }
    std::printf("  %s: %zu HRDFs of %dx%d, first HRDF mean %.4g\n", object.name.c_str(), y.n(), y.m1, y.m2,
                sum / static_cast<double>(hrdf.size()));
    if (!(sum > 0.0)) {
      std::fprintf(stderr, "decode_sample: %s: the first HRDF decodes to zero\n", object.name.c_str());
      return 1;
    }
  }
  return 0;
}
