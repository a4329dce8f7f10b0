// SPDX-License-Identifier: Apache-2.0
// HRDFs from other tools as NumPy .npy files: float32 or float64, C order, shape
// n x m1 x m2 (one plane, taken as Y) or n x m1 x m2 x 3 (linear RGB, converted to YCbCr).
#pragma once

#include <filesystem>

#include "slf/core/raw_slf.h"

namespace slf::cook {

struct NpyHrdfs {
  RawSlf slf;     // planes beyond `planes` are zero
  int planes = 1; // 1 (Y only) or 3
};

// Reads versions 1.0, 2.0 and 3.0, dtype '<f4' or '<f8', C order. The result is named after
// the file's stem and carries `peak` (Eq. 5's l, positive and finite). Throws
// std::runtime_error whose message starts with the path and says what is wrong (cannot open,
// bad magic, unsupported version, dtype, fortran_order or shape, malformed header, truncated
// data or bytes after it, non-finite or out-of-float-range values with their flat and HRDF
// index). Safe on untrusted files: never reads past the file, checks the shape (at most 2^31
// values) against the file size before allocating, reads in bounded chunks.
NpyHrdfs read_npy_hrdfs(const std::filesystem::path& path, float peak);

// Writes `plane` as float32 n x m1 x m2, version 1.0 with numpy's 64-byte aligned header (for
// tests and for exporting results). Writes `path`.tmp and renames it over `path`, so a failed
// write leaves no partial file. Throws std::runtime_error starting with the path.
void write_npy_plane(const std::filesystem::path& path, const HrdfPlane& plane);

} // namespace slf::cook
