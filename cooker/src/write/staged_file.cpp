// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/write/staged_file.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

namespace slf::cook {
namespace {

std::filesystem::path folder_of(const std::filesystem::path& p) {
  return p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
}

[[noreturn]] void fail(const std::filesystem::path& target, const std::string& what, int err) {
  throw std::runtime_error(fmt::format("{}: {}: {}", target.string(), what, std::strerror(err)));
}

[[noreturn]] void abandon(const std::filesystem::path& target, const std::string& temp, int fd, const std::string& what) {
  const int err = errno;
  ::close(fd);
  ::unlink(temp.c_str());
  fail(target, what, err);
}

// A new, unique temporary beside `target` (mode 0644): its path and an open descriptor.
std::pair<std::string, int> create_temporary(const std::filesystem::path& target) {
  const std::filesystem::path dir = folder_of(target);
  std::string name = ".";
  name.append(target.filename().string()).append(".tmp-XXXXXX");
  std::string temp = (dir / name).string();
  const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0) fail(target, "cannot create a temporary file in " + dir.string(), errno);
  if (::fchmod(fd, 0644) != 0) abandon(target, temp, fd, "cannot set permissions");
  return {std::move(temp), fd};
}

void sync_and_close(const std::filesystem::path& target, const std::string& temp, int fd) {
  if (::fsync(fd) != 0) abandon(target, temp, fd, "cannot sync");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    fail(target, "cannot close", err);
  }
}

} // namespace

StagedFile::StagedFile(std::filesystem::path target, std::span<const std::byte> bytes) : target_(std::move(target)) {
  auto [temp, fd] = create_temporary(target_);
  const auto* p = reinterpret_cast<const char*>(bytes.data());
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      abandon(target_, temp, fd, "cannot write");
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  sync_and_close(target_, temp, fd);
  temp_ = std::move(temp);
}

StagedFile::StagedFile(std::filesystem::path target, const WriteTemporary& write) : target_(std::move(target)) {
  auto [temp, fd] = create_temporary(target_);
  try {
    write(temp);
  } catch (...) {
    ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  // The writer wrote through its own handle; this descriptor is the same file, so syncing it
  // makes the writer's bytes durable.
  sync_and_close(target_, temp, fd);
  temp_ = std::move(temp);
}

StagedFile::StagedFile(StagedFile&& other) noexcept
    : target_(std::move(other.target_)), temp_(std::exchange(other.temp_, std::string())) {}

StagedFile::~StagedFile() {
  if (!temp_.empty()) ::unlink(temp_.c_str());
}

void StagedFile::commit() {
  if (temp_.empty()) throw std::logic_error(target_.string() + ": nothing staged to commit");
  if (::rename(temp_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp_.c_str());
    temp_.clear();
    throw std::runtime_error(
        fmt::format("{}: cannot rename the temporary file into place: {}", target_.string(), std::strerror(err)));
  }
  temp_.clear();
  // Make the rename itself durable; the data is already synced, so a failure here is not an
  // error of the write.
  if (const int dfd = ::open(folder_of(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomically(const std::filesystem::path& target, std::span<const std::byte> bytes) {
  StagedFile(target, bytes).commit();
}

void write_file_atomically(const std::filesystem::path& target, const StagedFile::WriteTemporary& write) {
  StagedFile(target, write).commit();
}

} // namespace slf::cook
