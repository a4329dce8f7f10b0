// SPDX-License-Identifier: Apache-2.0
// A persistently mapped staging ring for streaming uploads, as engines stream: the CPU writes
// each frame's uploads into one segment of a buffer mapped once (GL_MAP_PERSISTENT_BIT |
// GL_MAP_COHERENT_BIT) and the GPU copies them into place (glCopyNamedBufferSubData), so an
// upload never waits for the driver to take a copy of client memory. Three segments, each
// guarded by a fence: a segment is written again only once the GPU has finished the copies of
// the frame that last used it.
//
// Threading: the GL thread only (the context must be current); not copyable.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <epoxy/gl.h>

#include "slf/gl/gl_result.h"

namespace slf::gl {

class UploadRing {
public:
  // `segment_bytes` per frame (>= 1). Fails when the context cannot map the buffer.
  static GlResult<UploadRing> create(std::uint64_t segment_bytes);
  UploadRing(UploadRing&&) noexcept;
  UploadRing& operator=(UploadRing&&) noexcept;
  UploadRing(const UploadRing&) = delete;
  UploadRing& operator=(const UploadRing&) = delete;
  ~UploadRing();

  // Starts a frame's uploads in the next segment, waiting (rarely: three frames later) for the
  // GPU to be done with it.
  void begin_frame();
  // Ends the frame: fences the segment's copies.
  void end_frame();
  // Copies `bytes` to `destination` at `offset` through the current segment; false (nothing
  // done) when the segment has no room left, so the caller uploads directly or waits a frame.
  bool upload(GLuint destination, std::uint64_t offset, std::span<const std::byte> bytes);

  std::uint64_t segment_bytes() const { return segment_; }
  std::uint64_t staged_bytes() const { return staged_; } // in total, for stats and tests

private:
  UploadRing() = default;
  void release();
  GLuint buffer_ = 0;
  std::byte* mapped_ = nullptr;
  std::uint64_t segment_ = 0, used_ = 0, staged_ = 0;
  int current_ = 0;
  bool in_frame_ = false;
  std::array<GLsync, 3> fences_{};
};

} // namespace slf::gl
