// SPDX-License-Identifier: Apache-2.0
// Helpers for the glTF import tests: a fresh temporary folder per test, and a small builder of
// .gltf files (JSON + one .bin buffer) so that each test states exactly the bytes it imports.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "slf/cook/import/gltf_import.h"

namespace slf::cook::testing {

namespace fs = std::filesystem;
using nlohmann::json;

inline constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126;

// The third-party sample models, tests/data/gltf-samples (tests/cooker/import/CMakeLists.txt
// passes the folder).
inline fs::path samples_dir() { return fs::path(SLF_GLTF_SAMPLES); }


class TempDirTest : public ::testing::Test {
protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->name());
    for (char& c : name)
      if (c == '/') c = '_';
    dir_ = fs::temp_directory_path() / ("slf_gltf_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + name);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static void write_bytes(const fs::path& p, const std::vector<unsigned char>& bytes) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  static void write_text(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
  }
  static std::vector<unsigned char> read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

// Builds one glTF document with a single external buffer "<name>.bin".
struct GltfBuilder {
  json doc = {{"asset", {{"version", "2.0"}}}, {"buffers", json::array()}, {"bufferViews", json::array()},
              {"accessors", json::array()}, {"meshes", json::array()}, {"nodes", json::array()},
              {"scenes", json::array({json{{"nodes", json::array()}}})}, {"scene", 0}};
  std::vector<unsigned char> bin;

  template <class T> int view(const std::vector<T>& data, int stride = 0) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    const std::size_t offset = bin.size();
    bin.resize(offset + data.size() * sizeof(T));
    if (!data.empty()) std::memcpy(bin.data() + offset, data.data(), data.size() * sizeof(T));
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", data.size() * sizeof(T)}};
    if (stride) v["byteStride"] = stride;
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size() - 1);
  }
  int accessor(int view_index, int component, std::size_t count, const std::string& type, bool normalized = false,
               std::size_t offset = 0) {
    json a = {{"componentType", component}, {"count", count}, {"type", type}};
    if (view_index >= 0) a["bufferView"] = view_index;
    if (offset) a["byteOffset"] = offset;
    if (normalized) a["normalized"] = true;
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size() - 1);
  }
  int floats(const std::vector<float>& v, const std::string& type, int components) {
    return accessor(view(v), kFloat, v.size() / static_cast<std::size_t>(components), type);
  }
  // A node with one mesh of one primitive; returns the node index. Root unless `root` is false.
  int mesh_node(const json& primitive, json node = json::object(), bool root = true) {
    doc["meshes"].push_back({{"primitives", json::array({primitive})}});
    node["mesh"] = doc["meshes"].size() - 1;
    doc["nodes"].push_back(node);
    const int n = static_cast<int>(doc["nodes"].size() - 1);
    if (root) doc["scenes"][0]["nodes"].push_back(n);
    return n;
  }
  fs::path write(const fs::path& dir, const std::string& name = "scene") {
    json d = doc;
    d["buffers"] = json::array({json{{"uri", name + ".bin"}, {"byteLength", bin.size()}}});
    fs::create_directories(dir);
    std::ofstream(dir / (name + ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
    std::ofstream(dir / (name + ".gltf"), std::ios::binary) << d.dump(1);
    return dir / (name + ".gltf");
  }
};

// Expects import_gltf(path) to throw ImportError whose message contains every fragment.
inline void expect_import_error(const fs::path& path, const std::vector<std::string>& fragments,
                                const ImportOptions& options = {}) {
  try {
    (void)import_gltf(path, options);
    ADD_FAILURE() << "import of " << path << " succeeded; expected an error";
  } catch (const ImportError& e) {
    const std::string what = e.what();
    for (const std::string& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "message: " << what << "\nmissing: " << f;
  }
}

} // namespace slf::cook::testing
