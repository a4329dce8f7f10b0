// SPDX-License-Identifier: Apache-2.0
// libFuzzer target for the .npy HRDF reader (slf-eval --input): any bytes give HRDFs of the
// shape the header declares, every value finite, or a std::runtime_error naming the file;
// never a crash, a sanitizer report, a read past the file or an allocation the file's size
// does not justify.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "slf/cook/eval/npy_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "slf-npy-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data())) std::abort();
    return std::filesystem::path(pattern) / "hrdfs.npy";
  }();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const slf::cook::NpyHrdfs h = slf::cook::read_npy_hrdfs(path, 1.0f);
    for (const slf::HrdfPlane& p : h.slf.planes)
      for (const float v : p.values)
        if (!std::isfinite(v)) std::abort(); // the reader promises finite values
  } catch (const std::runtime_error&) {
    // the documented failure
  }
  return 0;
}
