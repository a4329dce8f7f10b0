// SPDX-License-Identifier: Apache-2.0
// Reading the files a glTF scene names, without trusting it: URIs are percent-decoded and must
// resolve to a regular file inside the scene's folder; every read is capped in size and
// counted against a total; .glb containers are validated before any chunk is used.
//
// Internal to the importer. Functions throw std::runtime_error whose message says what is
// wrong without the scene file's name (the caller prefixes it and the element).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace slf::cook::import {

// RFC 3986 percent-decoding: "%2e" -> '.', every other byte as is ('+' stays '+'). Throws on
// a '%' not followed by two hex digits and on a decoded NUL byte.
std::string percent_decode(std::string_view uri);

// tinygltf's own decoding (dlib::urldecode: also '+' -> ' ', lenient about bad escapes). The
// importer needs it only to recognise the path tinygltf asks for in its file callbacks.
std::string tinygltf_urldecode(std::string_view uri);

// Resolves a relative URI reference against `folder` (which must be canonical: absolute, no
// symlinks). Rejects, with a message saying which: a scheme ("file:", "http:"), an absolute
// path, a path that leaves the folder after normalisation ("a/../../x", "%2e%2e/x"), one whose
// symlinks lead out of the folder, a missing file, and anything not a regular file.
// Returns the canonical path of the file.
std::filesystem::path resolve_in_folder(const std::filesystem::path& folder, std::string_view uri);

// Reads whole files with a per-file cap and a running total across all reads.
class FileBudget {
public:
  FileBudget(std::uint64_t max_file_bytes, std::uint64_t max_total_bytes)
      : max_file_(max_file_bytes), max_total_(max_total_bytes) {}

  // The whole file. Throws when it cannot be opened or read, or when it (or the total so far)
  // exceeds a cap; the size is checked before anything is allocated.
  std::vector<unsigned char> read(const std::filesystem::path& path);

  std::uint64_t total() const { return total_; }
  // Every file read so far, in order (the scene's dependencies, for depfiles).
  const std::vector<std::filesystem::path>& files() const { return files_; }

private:
  std::vector<std::filesystem::path> files_;
  std::uint64_t max_file_;
  std::uint64_t max_total_;
  std::uint64_t total_ = 0;
};

// The two chunks of a binary glTF (GLB 2.0) container, pointing into the caller's bytes.
struct GlbChunks {
  std::span<const unsigned char> json;
  std::span<const unsigned char> bin; // empty when the file has no BIN chunk
};

// A GLB 2.0 container around the JSON `text` (padded with spaces to 4 bytes) and `bin` (no
// BIN chunk when empty; its length must already be a multiple of 4, as parse_glb's is).
// Throws std::runtime_error beyond 4 GiB.
std::vector<unsigned char> make_glb(const std::string& text, std::span<const unsigned char> bin);

// True when `bytes` starts with the GLB magic "glTF".
bool is_glb(std::span<const unsigned char> bytes);

// Validates the 12-byte header (magic, version 2, total length equal to the file size) and
// the chunk table (JSON first, BIN optional and second, lengths within the file, 4-byte
// multiples); unknown chunks after them are skipped as the spec says. Throws on the first
// violation with its byte offset.
GlbChunks parse_glb(std::span<const unsigned char> bytes);

} // namespace slf::cook::import
