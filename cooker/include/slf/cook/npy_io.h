// HRDFs from other tools as NumPy .npy files: float32 or float64, C order, shape
// n x m1 x m2 (one plane, taken as Y) or n x m1 x m2 x 3 (linear RGB, converted to YCbCr).
#pragma once

#include <filesystem>

#include "slf/raw_slf.h"

namespace slf::cook {

struct NpyHrdfs {
  RawSlf slf;     // planes beyond `planes` are zero
  int planes = 1; // 1 (Y only) or 3
};

// Throws std::runtime_error naming the file and what is wrong (bad magic, unsupported dtype
// or shape, truncated data, non-finite values with their index). Never reads past the file.
NpyHrdfs read_npy_hrdfs(const std::filesystem::path& path, float peak);

// Writes `plane` as float32 n x m1 x m2 (for tests and for exporting results).
void write_npy_plane(const std::filesystem::path& path, const HrdfPlane& plane);

} // namespace slf::cook
