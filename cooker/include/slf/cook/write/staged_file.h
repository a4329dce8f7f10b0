// SPDX-License-Identifier: Apache-2.0
// Writing output files so that a failure never leaves a half-written or lost file: the bytes
// go to a temporary file beside the target (same folder, so the rename is atomic; a unique
// name, so concurrent writers do not collide), are fsync'd, and only commit() renames the
// temporary over the target. A cook stages every output first and commits them only when all
// were written (cook.h), so a full disk or a bad path leaves every existing output intact.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

namespace slf::cook {

class StagedFile {
public:
  // Writes `bytes` to a new temporary file in target's folder (mode 0644). Throws
  // std::runtime_error "<target>: <what>: <system error>" on failure, leaving nothing behind.
  StagedFile(std::filesystem::path target, std::span<const std::byte> bytes);
  // For writers that stream or that only write to a path (tinyexr, stb_image_write, a large
  // .npy): `write` gets the temporary's path, writes the whole file there and throws on
  // failure; the file is then fsync'd. Any exception removes the temporary and propagates.
  using WriteTemporary = std::function<void(const std::filesystem::path& temporary)>;
  StagedFile(std::filesystem::path target, const WriteTemporary& write);
  ~StagedFile(); // removes the temporary unless committed
  StagedFile(StagedFile&& other) noexcept;
  StagedFile& operator=(StagedFile&&) = delete;
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  // Renames the temporary over the target (and syncs the folder). Throws std::runtime_error
  // as above; the temporary is then removed and the target keeps its old contents.
  void commit();
  const std::filesystem::path& target() const { return target_; }

private:
  std::filesystem::path target_;
  std::string temp_; // empty once committed or moved from
};

// StagedFile(target, bytes).commit(), and the same for a writer: the one atomic write path of
// every file the tools write (outputs, reports, depfiles, caches).
void write_file_atomically(const std::filesystem::path& target, std::span<const std::byte> bytes);
void write_file_atomically(const std::filesystem::path& target, const StagedFile::WriteTemporary& write);

} // namespace slf::cook
