// SPDX-License-Identifier: Apache-2.0
// Progress and cancellation, one way for all long work of the cooker (bake, cook, render,
// sweep) and every tool over it: the work reports ProgressInfo through a Progress callback;
// the callback returns false to cancel, and the work then throws Cancelled, leaving nothing
// half-written (outputs are staged, write/staged_file.h).
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace slf::cook {

// `done` of `total` units of `stage` ("bake": points, "render": rows, "encode": object-method
// pairs, "sweep": rows of the table...), and the item being worked on, when there is one.
// Every stage reports done = 0 first and done = total last unless cancelled.
struct ProgressInfo {
  std::string stage;
  std::string item;
  std::size_t done = 0;
  std::size_t total = 0;
};

// Return false to cancel. Who calls it, from which thread, is each entry point's to state;
// never two calls at once.
using Progress = std::function<bool(const ProgressInfo&)>;

// Thrown by every entry point whose Progress asked to stop: in which stage, after how much.
class Cancelled : public std::runtime_error {
public:
  explicit Cancelled(std::string stage = {}, std::size_t done = 0, std::size_t total = 0)
      : std::runtime_error("cancelled"), stage_(std::move(stage)), done_(done), total_(total) {}
  const std::string& stage() const { return stage_; }
  std::size_t done() const { return done_; }
  std::size_t total() const { return total_; }

private:
  std::string stage_;
  std::size_t done_, total_;
};

} // namespace slf::cook
