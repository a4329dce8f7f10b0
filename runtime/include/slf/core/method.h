// SPDX-License-Identifier: Apache-2.0
// What a compression method is, in one table: its name, what its per-cluster dictionary holds,
// how its coefficient indices are stored, whether HRDFs carry an exemplar id, and its CPU
// reference decoders. Everything in the runtime that depends on the method reads this row
// (the validator, the format's layout, the reader, the dispatch of decode.h), so a fifth method
// is its decoder file and one row here, plus its codec and one row in the cooker's registry
// (cooker/include/slf/cook/encode/codec_registry.h). tests/runtime/core/method_test.cpp checks
// that the table has one row per Method, in order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace slf {

enum class Method : std::uint8_t { ceob = 0, cpca = 1, sh = 2, ksvd = 3 };
inline constexpr int kMethodCount = 4;

struct EncodedPlane;

// How a coefficient's index is stored (docs/format.md, "Packed fields").
enum class IndexScheme : std::uint8_t {
  position, // the (row, column) of a non-zero of S: (r << 16) | c in memory, bits(m1) + bits(m2) stored
  atom,     // an id below `atoms` (component, atom, SH basis function): bits(atoms) stored
};

struct MethodTraits {
  Method method;
  std::string_view name;         // lower case, as flags, configs, files and reports spell it
  std::string_view display_name; // as the paper and the UIs spell it
  bool clustered;                // HRDFs are clustered (tau); false: one global basis (SH)
  bool has_exemplars;            // each HRDF stores an exemplar id below `atoms` (CEOB's M_i)
  IndexScheme index;
  std::uint32_t max_atoms;       // the largest `atoms` the layout and its index widths allow
  // Dictionary floats of one cluster at m1 x m2 with `atoms` atoms (encoded_plane.h layouts).
  std::size_t (*dictionary_floats)(int m1, int m2, std::uint32_t atoms);
  // The reference decoders of decode.h for this method, at the encoded resolution.
  float (*decode_sample)(const EncodedPlane& plane, std::size_t i, int xi1, int xi2);
  void (*decode_hrdf)(const EncodedPlane& plane, std::size_t i, std::span<float> out);
};

// Every method, in Method order. Lives for the program's lifetime; any thread may read it.
std::span<const MethodTraits> method_table();
// The row of `m`. Precondition: m is one of the enumerators (a byte from a file is checked
// against kMethodCount first).
const MethodTraits& method_traits(Method m);
// The method named `name` ("ceob", "cpca", "sh", "ksvd"), or nullptr.
const MethodTraits* find_method(std::string_view name);
// The names, comma separated ("ceob, cpca, sh, ksvd"): for messages that list the choices.
std::string_view method_names();

} // namespace slf
