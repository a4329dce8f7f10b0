// Writing output files so that a failure never leaves a half-written or lost file: the bytes
// go to a temporary file beside the target (same folder, so the rename is atomic; a unique
// name, so concurrent writers do not collide), are fsync'd, and only commit() renames the
// temporary over the target. A cook stages every output first and commits them only when all
// were written (cook.h), so a full disk or a bad path leaves every existing output intact.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

namespace slf::cook {

class StagedFile {
public:
  // Writes `bytes` to a new temporary file in target's folder (mode 0644). Throws
  // std::runtime_error "<target>: <what>: <system error>" on failure, leaving nothing behind.
  StagedFile(std::filesystem::path target, std::span<const std::byte> bytes);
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

// StagedFile(target, bytes).commit().
void write_file_atomically(const std::filesystem::path& target, std::span<const std::byte> bytes);

} // namespace slf::cook
