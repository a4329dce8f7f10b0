// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/eval/npy_io.h"

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "slf/math/ycbcr.h"
#include "staged_files.h"

namespace slf::cook {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class NpyTest : public ::testing::Test {
protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("slf_npy_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path file(const std::string& name) const { return dir_ / name; }

  fs::path dir_;
};

// A .npy file by hand: preamble for `version`, the dict padded to 64 bytes, then `data`.
std::string npy_bytes(const std::string& dict, const std::string& data, int version = 1) {
  const std::size_t len_bytes = version == 1 ? 2 : 4;
  std::string header = dict;
  const std::size_t unpadded = 8 + len_bytes + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::string out = "\x93NUMPY";
  out.push_back(static_cast<char>(version));
  out.push_back('\0');
  for (std::size_t b = 0; b < len_bytes; ++b) out.push_back(static_cast<char>((header.size() >> (8 * b)) & 0xFF));
  return out + header + data;
}

template <class T>
std::string le_bytes(const std::vector<T>& values) {
  std::string out;
  for (T v : values) {
    using U = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    const U bits = std::bit_cast<U>(v);
    for (std::size_t b = 0; b < sizeof(T); ++b) out.push_back(static_cast<char>((bits >> (8 * b)) & 0xFF));
  }
  return out;
}

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string dict(const std::string& descr, const std::string& shape, const std::string& fortran = "False") {
  return "{'descr': '" + descr + "', 'fortran_order': " + fortran + ", 'shape': " + shape + ", }";
}

// Reads `path` expecting a std::runtime_error whose message starts with the path and
// contains `needle`.
void expect_error(const fs::path& path, const std::string& needle) {
  try {
    read_npy_hrdfs(path, 1.0f);
    ADD_FAILURE() << path << " was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path.string(), 0), 0u) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST_F(NpyTest, RoundTripsAPlane) {
  HrdfPlane plane(3, 4, 2);
  for (std::size_t i = 0; i < plane.values.size(); ++i) plane.values[i] = 0.25f * static_cast<float>(i) - 1.0f;
  plane.values[5] = 1e-30f;
  const fs::path path = file("plane.npy");
  write_npy_plane(path, plane);
  // numpy's layout: version 1.0, data 64-byte aligned, nothing after the data.
  EXPECT_EQ(fs::file_size(path) % 64, (plane.values.size() * 4) % 64);
  EXPECT_FALSE(slf::testing::holds_staged_temporaries(path.parent_path()));
  const NpyHrdfs got = read_npy_hrdfs(path, 7.5f);
  EXPECT_EQ(got.planes, 1);
  EXPECT_EQ(got.slf.n, 3u);
  EXPECT_EQ(got.slf.m1, 4);
  EXPECT_EQ(got.slf.m2, 2);
  EXPECT_EQ(got.slf.peak, 7.5f);
  EXPECT_EQ(got.slf.name, "plane");
  EXPECT_EQ(got.slf.plane(PlaneId::y).values, plane.values);
  for (float v : got.slf.plane(PlaneId::cb).values) EXPECT_EQ(v, 0.0f);
  for (float v : got.slf.plane(PlaneId::cr).values) EXPECT_EQ(v, 0.0f);
}

TEST_F(NpyTest, HeaderIsWhatNumpyWrites) {
  HrdfPlane plane(2, 3, 4);
  const fs::path path = file("h.npy");
  write_npy_plane(path, plane);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GE(bytes.size(), 64u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  EXPECT_EQ((10 + len) % 64, 0u);
  const std::string header = bytes.substr(10, len);
  EXPECT_EQ(header.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 4), }", 0), 0u) << header;
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(bytes.size(), 10 + len + 2 * 3 * 4 * 4);
}

TEST_F(NpyTest, RgbBecomesYCbCr) {
  const int n = 2, m1 = 3, m2 = 2;
  std::vector<float> rgb;
  for (int k = 0; k < n * m1 * m2; ++k) {
    rgb.push_back(0.1f * static_cast<float>(k));
    rgb.push_back(1.0f + 0.05f * static_cast<float>(k));
    rgb.push_back(2.0f - 0.1f * static_cast<float>(k));
  }
  const fs::path path = file("rgb.npy");
  write_file(path, npy_bytes(dict("<f4", "(2, 3, 2, 3)"), le_bytes(rgb)));
  const NpyHrdfs got = read_npy_hrdfs(path, 1.0f);
  EXPECT_EQ(got.planes, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < m1; ++a)
      for (int b = 0; b < m2; ++b) {
        const std::size_t k = static_cast<std::size_t>((i * m1 + a) * m2 + b);
        const glm::vec3 expected = rgb_to_ycbcr({rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2]});
        EXPECT_EQ(got.slf.plane(PlaneId::y).at(static_cast<std::size_t>(i), a, b), expected.x);
        EXPECT_EQ(got.slf.plane(PlaneId::cb).at(static_cast<std::size_t>(i), a, b), expected.y);
        EXPECT_EQ(got.slf.plane(PlaneId::cr).at(static_cast<std::size_t>(i), a, b), expected.z);
      }
}

TEST_F(NpyTest, ReadsFloat64AndLaterVersions) {
  const std::vector<double> values{0.5, -2.25, 1e-3, 3.0, 1.0 / 3.0, 42.0};
  for (int version : {1, 2, 3}) {
    const fs::path path = file("f8_v" + std::to_string(version) + ".npy");
    // Key order and spacing differ from numpy's own; the parser does not depend on them.
    write_file(path, npy_bytes("{\"shape\": (1, 2, 3), \"fortran_order\": False, \"descr\": \"<f8\"}", le_bytes(values),
                               version));
    const NpyHrdfs got = read_npy_hrdfs(path, 1.0f);
    ASSERT_EQ(got.slf.plane(PlaneId::y).values.size(), values.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      EXPECT_EQ(got.slf.plane(PlaneId::y).values[k], static_cast<float>(values[k])) << "version " << version;
  }
}

TEST_F(NpyTest, RejectsTruncatedData) {
  const fs::path path = file("short.npy");
  write_file(path, npy_bytes(dict("<f4", "(2, 2, 2)"), le_bytes(std::vector<float>(7, 1.0f))));
  expect_error(path, "truncated data");
  // Every truncation of a valid file is rejected, never read past.
  write_file(path, npy_bytes(dict("<f4", "(1, 2, 2)"), le_bytes(std::vector<float>(4, 1.0f))));
  std::ifstream in(path, std::ios::binary);
  const std::string full((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  for (std::size_t len = 0; len < full.size(); ++len) {
    const fs::path cut = file("cut.npy");
    write_file(cut, full.substr(0, len));
    EXPECT_THROW(read_npy_hrdfs(cut, 1.0f), std::runtime_error) << "length " << len;
  }
}

TEST_F(NpyTest, RejectsTrailingBytes) {
  const fs::path path = file("long.npy");
  write_file(path, npy_bytes(dict("<f4", "(1, 1, 2)"), le_bytes(std::vector<float>(3, 1.0f))));
  expect_error(path, "unexpected bytes");
}

TEST_F(NpyTest, RejectsBadMagic) {
  const fs::path path = file("magic.npy");
  std::string bytes = npy_bytes(dict("<f4", "(1, 1, 1)"), le_bytes(std::vector<float>{1.0f}));
  bytes[1] = 'X';
  write_file(path, bytes);
  expect_error(path, "bad magic");
}

TEST_F(NpyTest, RejectsUnsupportedVersion) {
  const fs::path path = file("v4.npy");
  write_file(path, npy_bytes(dict("<f4", "(1, 1, 1)"), le_bytes(std::vector<float>{1.0f}), 4));
  expect_error(path, "version 4.0");
}

TEST_F(NpyTest, RejectsFortranOrder) {
  const fs::path path = file("fortran.npy");
  write_file(path, npy_bytes(dict("<f4", "(1, 1, 1)", "True"), le_bytes(std::vector<float>{1.0f})));
  expect_error(path, "fortran_order");
}

TEST_F(NpyTest, RejectsUnsupportedDtype) {
  const fs::path path = file("int.npy");
  write_file(path, npy_bytes(dict("<i4", "(1, 1, 1)"), std::string(4, '\0')));
  expect_error(path, "'<i4'");
}

TEST_F(NpyTest, RejectsBigEndian) {
  const fs::path path = file("be.npy");
  write_file(path, npy_bytes(dict(">f4", "(1, 1, 1)"), std::string(4, '\0')));
  expect_error(path, "big-endian");
}

TEST_F(NpyTest, RejectsShapesOfTheWrongRank) {
  for (const std::string shape : {"()", "(4,)", "(2, 2)", "(1, 1, 1, 1, 1)"}) {
    const fs::path path = file("rank.npy");
    write_file(path, npy_bytes(dict("<f4", shape), std::string(4, '\0')));
    expect_error(path, "rank");
  }
  const fs::path path = file("rgba.npy");
  write_file(path, npy_bytes(dict("<f4", "(1, 1, 1, 4)"), std::string(16, '\0')));
  expect_error(path, "last axis must be 3");
}

TEST_F(NpyTest, RejectsShapesThatOverflow) {
  const fs::path path = file("huge.npy");
  // The product wraps around 2^64 to a small number; it must be caught before multiplying.
  write_file(path, npy_bytes(dict("<f4", "(4294967296, 4294967296, 1)"), std::string(4, '\0')));
  expect_error(path, "more than");
  write_file(path, npy_bytes(dict("<f4", "(99999999999999999999999, 1, 1)"), std::string(4, '\0')));
  expect_error(path, "too large");
  // Within the cap but far larger than the file: rejected before allocating.
  write_file(path, npy_bytes(dict("<f8", "(1024, 1024, 1024)"), std::string(8, '\0')));
  expect_error(path, "truncated data");
}

TEST_F(NpyTest, RejectsMalformedHeaders) {
  const fs::path path = file("bad.npy");
  for (const std::string d : {"{'descr': '<f4', 'fortran_order': False}", "{'descr': '<f4', 'fortran_order': False, "
                                                                           "'shape': (1, 1, 1), 'extra': 1}",
                              "{'descr': '<f4' 'fortran_order': False, 'shape': (1, 1, 1)}",
                              "{'descr': '<f4', 'fortran_order': maybe, 'shape': (1, 1, 1)}",
                              "{'descr': '<f4', 'fortran_order': False, 'shape': (1, -1, 1)}", "not a dict"}) {
    write_file(path, npy_bytes(d, std::string(4, '\0')));
    expect_error(path, "header");
  }
  // A header length beyond the file.
  std::string bytes = npy_bytes(dict("<f4", "(1, 1, 1)"), std::string(4, '\0'));
  bytes[8] = '\xFF';
  bytes[9] = '\x7F';
  write_file(path, bytes);
  expect_error(path, "header");
}

TEST_F(NpyTest, RejectsNonFiniteValuesNamingTheIndex) {
  std::vector<float> values(2 * 2 * 3, 1.0f);
  values[9] = std::numeric_limits<float>::quiet_NaN();
  const fs::path path = file("nan.npy");
  write_file(path, npy_bytes(dict("<f4", "(2, 2, 3)"), le_bytes(values)));
  expect_error(path, "flat index 9 (HRDF 1)");
  std::vector<double> big(4, 1.0);
  big[2] = 1e300; // finite as float64, infinite as float32
  write_file(path, npy_bytes(dict("<f8", "(1, 2, 2)"), le_bytes(big)));
  expect_error(path, "flat index 2");
}

TEST_F(NpyTest, MissingFileNamesThePath) {
  expect_error(file("does_not_exist.npy"), "does_not_exist.npy");
}

} // namespace
} // namespace slf::cook
