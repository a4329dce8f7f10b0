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

} // namespace

StagedFile::StagedFile(std::filesystem::path target, std::span<const std::byte> bytes) : target_(std::move(target)) {
  const std::filesystem::path dir = folder_of(target_);
  std::string name = ".";
  name.append(target_.filename().string()).append(".tmp-XXXXXX");
  std::string temp = (dir / name).string();
  auto fail = [&](const std::string& what, int err) {
    throw std::runtime_error(fmt::format("{}: {}: {}", target_.string(), what, std::strerror(err)));
  };
  const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0) fail("cannot create a temporary file in " + dir.string(), errno);
  auto abandon = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    fail(what, err);
  };
  if (::fchmod(fd, 0644) != 0) abandon("cannot set permissions");
  const auto* p = reinterpret_cast<const char*>(bytes.data());
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      abandon("cannot write");
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) abandon("cannot sync");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    fail("cannot close", err);
  }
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

} // namespace slf::cook
