// SPDX-License-Identifier: Apache-2.0
// The editor's scripted runs (slf-editor --script FILE): a JSON list of steps, each an object.
// A step's cook keys are the cooker config's own (method is the views' business, so every
// other key of docs/cook.md: clusters, exemplars, sparsity, error, chroma_subsample,
// objects, ...), applied on top of the current settings by the config reader and then proposed
// to the session, so an invalid value fails the run with the same message slf-cook gives.
// Its view keys set the panel (docs/editor.md lists them): views, size, error_view, gain,
// heat_scale, exposure, wipe, lod, flip, flip_method, camera; and undo, redo, restore.
#pragma once

#include <filesystem>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "slf/editor/editor_panel.h"
#include "slf/editor/session.h"

namespace slf::editor {

// "320x240" -> a view size, 16..4096 pixels each side; nullopt otherwise (--size, "size").
std::optional<std::pair<int, int>> parse_view_size(const std::string& text);

// Reads the script: a JSON array of objects, at most 1 MiB. Throws cook::CookError
// (invalid_arguments; io when unreadable) naming the file and the step ("step 3").
std::vector<std::string> read_script(const std::filesystem::path& file);

// Applies step `index` (0-based; its JSON object text) to the session and the panel. Throws
// cook::CookError naming the file, the step and the key.
void apply_script_step(const std::string& step, const std::filesystem::path& file, std::size_t index, Session& session, EditorPanel& panel);

} // namespace slf::editor
