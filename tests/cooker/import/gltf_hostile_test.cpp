// SPDX-License-Identifier: Apache-2.0
// Hostile and broken files: each fails with an ImportError naming the file, the element and
// the problem, before anything outside the scene folder is read or anything out of range is
// touched.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gltf_test_util.h"

namespace slf::cook {
namespace {

using namespace slf::cook::testing;

class GltfHostile : public TempDirTest {
protected:
  // A minimal valid scene (one triangle) whose buffer URI is `uri`.
  fs::path with_buffer_uri(const std::string& uri) {
    GltfBuilder b;
    b.mesh_node({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3)}}}});
    b.write(dir_ / "scene");
    json doc = json::parse(read_text(dir_ / "scene" / "scene.gltf"));
    doc["buffers"][0]["uri"] = uri;
    write_text(dir_ / "scene" / "scene.gltf", doc.dump());
    return dir_ / "scene" / "scene.gltf";
  }
  static std::string read_text(const fs::path& p) {
    const auto b = read_bytes(p);
    return {b.begin(), b.end()};
  }
  fs::path write_doc(const json& doc, const std::string& name = "scene.gltf") {
    write_text(dir_ / name, doc.dump());
    return dir_ / name;
  }
  // A copy of the secret outside the scene folder; the scene must never read it.
  void plant_secret() { write_bytes(dir_ / "secret.bin", std::vector<unsigned char>(36, 0)); }
};

TEST_F(GltfHostile, AbsoluteUri) {
  plant_secret();
  expect_import_error(with_buffer_uri((dir_ / "secret.bin").string()), {"scene.gltf: buffer 0", "absolute path"});
}

TEST_F(GltfHostile, DotDotEscape) {
  plant_secret();
  expect_import_error(with_buffer_uri("../secret.bin"), {"scene.gltf: buffer 0", "leaves the scene folder"});
  expect_import_error(with_buffer_uri("sub/../../secret.bin"), {"leaves the scene folder"});
}

TEST_F(GltfHostile, PercentEncodedEscape) {
  plant_secret();
  expect_import_error(with_buffer_uri("%2e%2e/secret.bin"), {"buffer 0", "decoded '../secret.bin'", "leaves the scene folder"});
  expect_import_error(with_buffer_uri("%2E%2E%2Fsecret.bin"), {"leaves the scene folder"});
  expect_import_error(with_buffer_uri("bad%zzescape.bin"), {"malformed percent-escape"});
}

TEST_F(GltfHostile, SchemeUri) {
  expect_import_error(with_buffer_uri("file:///etc/passwd"), {"has a scheme"});
}

TEST_F(GltfHostile, SymlinkOutOfTheFolder) {
  plant_secret();
  const fs::path scene = with_buffer_uri("link.bin");
  fs::create_symlink(dir_ / "secret.bin", dir_ / "scene" / "link.bin");
  expect_import_error(scene, {"buffer 0", "symlink leads outside the scene folder"});
  // A symlink that stays inside the folder is fine.
  fs::remove(dir_ / "scene" / "link.bin");
  fs::create_symlink(dir_ / "scene" / "scene.bin", dir_ / "scene" / "link.bin");
  EXPECT_NO_THROW((void)import_gltf(scene));
}

TEST_F(GltfHostile, MissingBufferFile) {
  expect_import_error(with_buffer_uri("nowhere.bin"), {"scene.gltf: buffer 0", "not found"});
}

TEST_F(GltfHostile, GlbTruncatedAndBadMagic) {
  std::vector<unsigned char> glb = read_bytes(samples_dir() / "Box/glTF-Binary/Box.glb");
  ASSERT_GT(glb.size(), 100u);
  std::vector<unsigned char> half(glb.begin(), glb.begin() + static_cast<std::ptrdiff_t>(glb.size() / 2));
  write_bytes(dir_ / "half.glb", half);
  expect_import_error(dir_ / "half.glb", {"half.glb: GLB:", "truncated"});
  write_bytes(dir_ / "tiny.glb", std::vector<unsigned char>(glb.begin(), glb.begin() + 7));
  expect_import_error(dir_ / "tiny.glb", {"tiny.glb: GLB: truncated header"});
  std::vector<unsigned char> bad = glb;
  bad[3] = 'X';
  write_bytes(dir_ / "bad.glb", bad);
  expect_import_error(dir_ / "bad.glb", {"bad.glb: GLB: bad magic 'glTX'"});
  // A BIN chunk whose length runs past the file (tinygltf 2.7.0 misses its 8-byte header).
  std::vector<unsigned char> over = glb;
  const std::uint32_t json_len = over[12] | over[13] << 8 | over[14] << 16 | static_cast<std::uint32_t>(over[15]) << 24;
  const std::size_t bin_at = 20 + json_len;
  const std::uint32_t too_long = static_cast<std::uint32_t>(over.size() - bin_at);
  for (int k = 0; k < 4; ++k) over[bin_at + static_cast<std::size_t>(k)] = static_cast<unsigned char>(too_long >> (8 * k));
  write_bytes(dir_ / "over.glb", over);
  expect_import_error(dir_ / "over.glb", {"over.glb: GLB: chunk 1", "past the end of the file"});
}

TEST_F(GltfHostile, AccessorOutOfRange) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  b.doc["accessors"][pos]["byteOffset"] = 12; // 12 + 12*3 > 36
  b.doc["meshes"].push_back({{"name", "Floor"}, {"primitives", {{{"attributes", {{"POSITION", pos}}}}}}});
  b.doc["nodes"].push_back({{"mesh", 0}});
  b.doc["scenes"][0]["nodes"].push_back(0);
  expect_import_error(b.write(dir_),
                      {"scene.gltf: mesh 'Floor' primitive 0: attribute POSITION: accessor 0: byteOffset 12 + 12*3 exceeds bufferView 0 (length 36)"});
}

TEST_F(GltfHostile, BufferViewOutOfBuffer) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  b.doc["bufferViews"][0]["byteLength"] = 400;
  b.mesh_node({{"attributes", {{"POSITION", pos}}}});
  expect_import_error(b.write(dir_), {"mesh 0 primitive 0", "bufferView 0: byteOffset 0 + byteLength 400 exceeds buffer 0 (length 36)"});
}

TEST_F(GltfHostile, IndexOutOfRange) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  const int idx = b.accessor(b.view(std::vector<std::uint16_t>{0, 1, 7}), kUShort, 3, "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  expect_import_error(b.write(dir_), {"mesh 0 primitive 0: accessor 1: index 2 = 7 is not below the vertex count 3"});
}

TEST_F(GltfHostile, CountOverflow) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  b.doc["accessors"][pos]["count"] = std::uint64_t{1} << 62; // 12 * 2^62 wraps a 64-bit size
  b.mesh_node({{"attributes", {{"POSITION", pos}}}});
  expect_import_error(b.write(dir_), {"accessor 0: count 4611686018427387904 exceeds the cap"});
  // Within the cap, a count that needs more bytes than the view holds.
  b.doc["accessors"][pos]["count"] = 1000;
  expect_import_error(b.write(dir_), {"accessor 0: byteOffset 0 + 12*1000 exceeds bufferView 0"});
}

TEST_F(GltfHostile, SparseIndexOutOfRange) {
  GltfBuilder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  b.doc["accessors"][pos]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", b.view(std::vector<std::uint8_t>{9, 0, 0, 0})}, {"componentType", kUByte}}},
      {"values", {{"bufferView", b.view(std::vector<float>{1, 0, 0})}}}};
  b.mesh_node({{"attributes", {{"POSITION", pos}}}});
  expect_import_error(b.write(dir_), {"accessor 0: sparse index 0 = 9 is not below count 3"});
}

// A PNG signature and an IHDR chunk claiming 100000 x 100000 pixels, and nothing else.
std::vector<unsigned char> huge_png_header() {
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (std::uint32_t v : {100000u, 100000u})
    for (int k = 3; k >= 0; --k) png.push_back(static_cast<unsigned char>(v >> (8 * k)));
  png.insert(png.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0}); // 8-bit RGBA, then a (wrong) CRC
  return png;
}

TEST_F(GltfHostile, HugeImageDimensions) {
  GltfBuilder b;
  b.mesh_node({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3)}}}});
  b.doc["images"] = {{{"uri", "huge.png"}}};
  write_bytes(dir_ / "huge.png", huge_png_header());
  expect_import_error(b.write(dir_), {"scene.gltf: image 0 'huge.png'", "dimensions 100000x100000 exceed the limits"});
}

// Found by fuzz.image_decode_fuzz (tests/fuzz/regressions/image_decode_fuzz): stb_image would
// allocate what a PNG chunk declares (1.2 GB from 319 bytes) and inflate image data without
// bound (the bomb: a 16x16 image whose data inflates to 64 MiB). Both are refused before
// stb_image decodes, in the normal build too, where the fuzzers do not run.
TEST_F(GltfHostile, PngChunksAndImageDataStayWithinTheFileAndTheHeader) {
  const fs::path regressions = fs::path(SLF_FUZZ_REGRESSIONS) / "image_decode_fuzz";
  for (const auto& [file, message] : std::vector<std::pair<const char*, const char*>>{
           {"png_chunk_declares_1_2_GB", "but the file has"},
           {"png_deflate_bomb_64_MiB", "does not inflate to the 16x16 image the header declares"}}) {
    SCOPED_TRACE(file);
    GltfBuilder b;
    b.mesh_node({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3)}}}});
    b.doc["images"] = {{{"uri", "image.png"}}};
    fs::copy_file(regressions / file, dir_ / "image.png", fs::copy_options::overwrite_existing);
    expect_import_error(b.write(dir_), {"image 0 'image.png'", message});
  }
}

TEST_F(GltfHostile, ImageFormatsOtherThanPngOrJpeg) {
  GltfBuilder b;
  b.mesh_node({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3)}}}});
  b.doc["images"] = {{{"uri", "pic.gif"}, {"name", "Sky"}}};
  write_text(dir_ / "pic.gif", "GIF89a\x01\x00\x01\x00");
  expect_import_error(b.write(dir_), {"image 0 'Sky'", "only PNG and JPEG", "GIF"});
}

TEST_F(GltfHostile, UnsupportedRequiredExtension) {
  GltfBuilder b;
  b.mesh_node({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3)}}}});
  b.doc["extensionsUsed"] = {"KHR_texture_transform", "EXT_meshopt_compression"};
  b.doc["extensionsRequired"] = {"EXT_meshopt_compression"};
  expect_import_error(b.write(dir_), {"extensionsRequired lists 'EXT_meshopt_compression'"});
  // Used but not required: a warning, and the scene imports.
  b.doc["extensionsRequired"] = json::array();
  const Scene s = import_gltf(b.write(dir_));
  EXPECT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(), [](const ImportWarning& w) {
    return w.code == ImportWarningCode::unsupported_extension && w.message.find("KHR_texture_transform") != std::string::npos;
  }));
}

TEST_F(GltfHostile, UnknownSlfExtrasKey) {
  GltfBuilder b;
  b.doc["materials"] = {{{"name", "Ring"}, {"extras", {{"slf_condutor", "gold"}, {"author", "x"}}}}};
  b.mesh_node({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3)}}}, {"material", 0}});
  expect_import_error(b.write(dir_), {"material 'Ring': extras: unknown key 'slf_condutor'"});
  b.doc["materials"][0]["extras"] = {{"slf_conductor", "copper"}};
  expect_import_error(b.write(dir_), {"slf_conductor 'copper' is not a preset"});
}

TEST_F(GltfHostile, CapsAndMalformedJson) {
  GltfBuilder b;
  b.mesh_node({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3)}}}});
  const fs::path file = b.write(dir_);
  ImportOptions o;
  o.max_file_bytes = 16;
  expect_import_error(file, {"scene.gltf:", "over the cap max_file_bytes = 16"}, o);
  json deep = b.doc;
  json nest = json::array();
  for (int i = 0; i < 200; ++i) nest = json::array({nest});
  deep["extras"] = nest;
  expect_import_error(write_doc(deep, "deep.gltf"), {"deep.gltf: JSON nesting depth"});
  write_text(dir_ / "broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, ");
  expect_import_error(dir_ / "broken.gltf", {"broken.gltf: invalid JSON"});
  write_text(dir_ / "v1.gltf", "{\"asset\": {\"version\": \"1.0\"}}");
  expect_import_error(dir_ / "v1.gltf", {"v1.gltf: asset.version '1.0'"});
  expect_import_error(dir_ / "does_not_exist.gltf", {"does_not_exist.gltf: cannot open"});
}

TEST_F(GltfHostile, NodeCycle) {
  GltfBuilder b;
  b.mesh_node({{"attributes", {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3)}}}});
  b.doc["nodes"][0]["children"] = {0};
  expect_import_error(b.write(dir_), {"node 0 is reached twice"});
}

} // namespace
} // namespace slf::cook
