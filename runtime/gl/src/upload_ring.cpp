// SPDX-License-Identifier: Apache-2.0
#include "slf/gl/upload_ring.h"

#include <cstring>

#include <fmt/format.h>

namespace slf::gl {

GlResult<UploadRing> UploadRing::create(std::uint64_t segment_bytes) {
  if (segment_bytes == 0) return GlResult<UploadRing>::failure("upload ring: a segment of 0 bytes");
  UploadRing r;
  r.segment_ = segment_bytes;
  const auto total = static_cast<GLsizeiptr>(3 * segment_bytes);
  constexpr GLbitfield kFlags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
  glCreateBuffers(1, &r.buffer_);
  glNamedBufferStorage(r.buffer_, total, nullptr, kFlags);
  r.mapped_ = static_cast<std::byte*>(glMapNamedBufferRange(r.buffer_, 0, total, kFlags));
  if (r.mapped_ == nullptr)
    return GlResult<UploadRing>::failure(
        fmt::format("upload ring: cannot map {} bytes persistently (GL error 0x{:x})", total, glGetError()));
  return r;
}

UploadRing::UploadRing(UploadRing&& o) noexcept { *this = std::move(o); }

UploadRing& UploadRing::operator=(UploadRing&& o) noexcept {
  if (this != &o) {
    release();
    buffer_ = o.buffer_;
    mapped_ = o.mapped_;
    segment_ = o.segment_;
    used_ = o.used_;
    staged_ = o.staged_;
    current_ = o.current_;
    in_frame_ = o.in_frame_;
    fences_ = o.fences_;
    o.buffer_ = 0;
    o.mapped_ = nullptr;
    o.fences_ = {};
  }
  return *this;
}

UploadRing::~UploadRing() { release(); }

void UploadRing::release() {
  for (GLsync& f : fences_)
    if (f != nullptr) {
      glDeleteSync(f);
      f = nullptr;
    }
  if (buffer_ != 0) {
    glUnmapNamedBuffer(buffer_);
    glDeleteBuffers(1, &buffer_);
  }
  buffer_ = 0;
  mapped_ = nullptr;
}

void UploadRing::begin_frame() {
  current_ = (current_ + 1) % 3;
  used_ = 0;
  in_frame_ = true;
  if (GLsync& f = fences_[static_cast<std::size_t>(current_)]; f != nullptr) {
    // The copies of three frames ago: long done on any GPU that keeps up; wait if not.
    while (glClientWaitSync(f, GL_SYNC_FLUSH_COMMANDS_BIT, 1'000'000'000) == GL_TIMEOUT_EXPIRED) {
    }
    glDeleteSync(f);
    f = nullptr;
  }
}

void UploadRing::end_frame() {
  if (!in_frame_) return;
  in_frame_ = false;
  if (used_ > 0) fences_[static_cast<std::size_t>(current_)] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
}

bool UploadRing::upload(GLuint destination, std::uint64_t offset, std::span<const std::byte> bytes) {
  if (!in_frame_ || mapped_ == nullptr || bytes.size() > segment_ - used_) return false;
  const std::uint64_t at = static_cast<std::uint64_t>(current_) * segment_ + used_;
  std::memcpy(mapped_ + at, bytes.data(), bytes.size());
  glCopyNamedBufferSubData(buffer_, destination, static_cast<GLintptr>(at), static_cast<GLintptr>(offset),
                           static_cast<GLsizeiptr>(bytes.size()));
  used_ += (bytes.size() + 15) & ~std::uint64_t{15}; // keep copies 16-byte aligned
  if (used_ > segment_) used_ = segment_;
  staged_ += bytes.size();
  return true;
}

} // namespace slf::gl
