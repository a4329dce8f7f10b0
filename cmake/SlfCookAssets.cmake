# SPDX-License-Identifier: Apache-2.0
# SlfCookAssets.cmake: cook glTF scenes into surface light field assets as part of a build.
#
#   find_package(slfkit CONFIG REQUIRED)                  # an installed slfkit, or
#   include(/path/to/slfkit/cmake/SlfCookAssets.cmake)   # a source tree
#   slf_cook_assets(TARGET <name>
#                   SCENES <scene.gltf|scene.glb>...
#                   [OPTIONS <slf-cook flags>...]
#                   [CONFIG <cook.json>]
#                   [OUTPUT_DIR <dir>]
#                   [CACHE_DIR <dir>]
#                   [JOB_POOL <pool>]
#                   [OUTPUTS_VAR <variable>])
#
# Adds one add_custom_command per scene that runs
#   slf-cook <scene> -o <OUTPUT_DIR> --depfile <depfile> [--config CONFIG] [--cache CACHE_DIR] OPTIONS
# and a custom target <name>, built by ALL, that depends on every output.
#
# Arguments
#   TARGET      Name of the custom target (added to ALL). Required.
#   SCENES      Scenes to cook; relative paths are relative to CMAKE_CURRENT_SOURCE_DIR. Each
#               scene stem must be unique within one call (the outputs share OUTPUT_DIR).
#   OPTIONS     Flags passed to every cook (see `slf-cook --help` and docs/cook.md), e.g.
#               `--method ceob --resolution 32`. -o/--output, --depfile, --config and --cache are
#               set by this function and may not appear here.
#   CONFIG      JSON config (`slf-cook --config`), relative to CMAKE_CURRENT_SOURCE_DIR. Every
#               cook depends on it: editing it re-cooks every scene of the call. Flags in OPTIONS
#               override it. When OPTIONS has no --method, the config's "method" key decides the
#               output names, so the config is read at configure time and also becomes a
#               configure dependency (editing it re-runs CMake).
#   OUTPUT_DIR  Folder of the outputs; relative to CMAKE_CURRENT_BINARY_DIR. Default:
#               ${CMAKE_CURRENT_BINARY_DIR}/<TARGET>.
#   CACHE_DIR   `slf-cook --cache` folder (unchanged bakes and encodings are loaded, not redone);
#               relative to CMAKE_CURRENT_BINARY_DIR. Default: no cache.
#   JOB_POOL    Ninja job pool for the cooks (each cook uses every core unless OPTIONS has
#               --threads; a pool of depth 1 runs one cook at a time). Ignored by other generators.
#   OUTPUTS_VAR Variable set in the caller's scope to the list of declared outputs.
#
# Outputs (declared as the custom command's OUTPUT, so the build knows them)
#   <OUTPUT_DIR>/<stem>.slf and <OUTPUT_DIR>/<stem>.gltf (.glb when the scene's extension is
#   .glb), or <stem>.<method>.slf and <stem>.<method>.gltf for each method when several are
#   given (in OPTIONS --method, or else the config's "method"); no glTF with --no-gltf. The copies
#   of the scene's buffers and images that slf-cook writes next to the cooked glTF are not
#   declared (their names are only known from the scene).
#
# Incremental builds and the depfile
#   Each command also has DEPFILE <CMAKE_CURRENT_BINARY_DIR>/slf_cook/<TARGET>/<stem>.d, which
#   slf-cook writes (Make syntax, after every output) listing every file the cook read: the
#   scene, its buffers and images, an environment .hdr and the config. Ninja and the Makefile
#   generators read it after the cook, so a change to any of those files re-cooks exactly the
#   scenes that read it, although only the scene itself (and CONFIG, and slf-cook) is a
#   configure-time DEPENDS. The paths passed to slf-cook are absolute, so the depfile holds
#   absolute paths; the commands are created under policy CMP0116 NEW (depfile paths relative to
#   the binary dir), set only inside this module's function: the includer's policies are left as
#   they were. Requires CMake >= 3.20 with a Ninja or Makefiles generator (3.21 for Xcode and
#   Visual Studio).
#
# The slf-cook executable
#   SLF_COOK_EXECUTABLE (cache variable): a path, an executable target name, or a generator
#   expression. Default: $<TARGET_FILE:slf-cook> when the slf-cook target exists (inside the
#   slfkit build), else the installed package's slfkit::slf-cook (find_package(slfkit) includes
#   this module), else the program slf-cook found on the PATH. A target (slf-cook or an
#   imported one) is a target-level dependency of the cooks; a path is a file-level one. Either
#   way, a rebuilt slf-cook re-cooks every scene.

if(CMAKE_VERSION VERSION_LESS 3.20)
  message(FATAL_ERROR "SlfCookAssets.cmake needs CMake >= 3.20 (DEPFILE for Ninja and Makefiles); this is ${CMAKE_VERSION}")
endif()

include_guard(GLOBAL)

# The functions record the policies in effect where they are defined (cmake_policy docs) and run
# under them wherever they are called: 3.20's (IN_LIST, CMP0116 NEW for the depfile paths), set
# here and popped at the end of this file, so the includer's own policies are left alone.
cmake_policy(PUSH)
cmake_policy(VERSION 3.20)
cmake_policy(SET CMP0116 NEW)

# The cache variable: settled when the module is included if the slf-cook target already
# exists, else at the first slf_cook_assets() call (the target may be defined in between, so
# the PATH is searched only then).
function(_slf_cook_resolve_executable search_path)
  if(SLF_COOK_EXECUTABLE)
    return()
  endif()
  if(TARGET slf-cook)
    set(SLF_COOK_EXECUTABLE "$<TARGET_FILE:slf-cook>" CACHE STRING
        "slf-cook used by slf_cook_assets(): a path, an executable target or a generator expression" FORCE)
  elseif(TARGET slfkit::slf-cook)
    set(SLF_COOK_EXECUTABLE "slfkit::slf-cook" CACHE STRING
        "slf-cook used by slf_cook_assets(): a path, an executable target or a generator expression" FORCE)
  elseif(search_path)
    unset(SLF_COOK_EXECUTABLE CACHE)
    find_program(SLF_COOK_EXECUTABLE NAMES slf-cook
                 DOC "slf-cook used by slf_cook_assets(): a path, an executable target or a generator expression")
  endif()
endfunction()
_slf_cook_resolve_executable(FALSE)

function(slf_cook_assets)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "TARGET;CONFIG;OUTPUT_DIR;CACHE_DIR;JOB_POOL;OUTPUTS_VAR"
                        "SCENES;OPTIONS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "slf_cook_assets: unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_TARGET)
    message(FATAL_ERROR "slf_cook_assets: TARGET <name> is required")
  endif()
  if(NOT arg_SCENES)
    message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): SCENES is empty")
  endif()

  # ---- the executable ----
  _slf_cook_resolve_executable(TRUE)
  if(NOT SLF_COOK_EXECUTABLE)
    message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): no slf-cook: set SLF_COOK_EXECUTABLE to its path")
  endif()
  set(exe "${SLF_COOK_EXECUTABLE}")
  set(exe_target "")
  if(exe MATCHES "^\\$<TARGET_FILE:([^>]+)>$")
    set(exe_target "${CMAKE_MATCH_1}")
  elseif(TARGET "${exe}")
    set(exe_target "${exe}")
  endif()
  if(exe_target)
    if(NOT TARGET "${exe_target}")
      message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): SLF_COOK_EXECUTABLE names target '${exe_target}', which does not exist")
    endif()
    set(command "$<TARGET_FILE:${exe_target}>")
    set(exe_depends "${exe_target}")  # target-level and file-level dependency
  else()
    if(NOT exe MATCHES "\\$<")
      if(NOT IS_ABSOLUTE "${exe}")
        get_filename_component(exe "${exe}" ABSOLUTE BASE_DIR "${CMAKE_BINARY_DIR}")
      endif()
      if(NOT EXISTS "${exe}")
        message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): SLF_COOK_EXECUTABLE '${exe}' does not exist")
      endif()
    endif()
    set(command "${exe}")
    set(exe_depends "${exe}")
  endif()

  # ---- options: what this function owns, and the methods (they name the outputs) ----
  set(methods "")
  set(write_gltf TRUE)
  set(in_method FALSE)
  foreach(opt IN LISTS arg_OPTIONS)
    if(in_method AND NOT opt MATCHES "^-")
      string(REPLACE "," ";" names "${opt}")
      list(APPEND methods ${names})
      continue()
    endif()
    set(in_method FALSE)
    if(opt MATCHES "^(-o|--output|--depfile|--config|--cache)(=.*)?$" OR opt MATCHES "^-o.")
      message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): OPTIONS may not contain '${opt}': "
                          "use OUTPUT_DIR, CONFIG and CACHE_DIR (the depfile is this function's)")
    elseif(opt STREQUAL "--method")
      set(in_method TRUE)
      set(methods "")  # a later --method replaces an earlier one, as in CLI11
    elseif(opt MATCHES "^--method=(.*)$")
      string(REPLACE "," ";" methods "${CMAKE_MATCH_1}")
    elseif(opt STREQUAL "--no-gltf")
      set(write_gltf FALSE)
    endif()
  endforeach()

  set(config_args "")
  set(config_depends "")
  if(arg_CONFIG)
    get_filename_component(config "${arg_CONFIG}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    if(NOT EXISTS "${config}")
      message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): CONFIG '${config}' does not exist")
    endif()
    set(config_args --config "${config}")
    set(config_depends "${config}")
    if(NOT methods)
      # The config decides the methods, hence the output names: read it now, and again
      # whenever it changes.
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${config}")
      file(READ "${config}" json)
      string(JSON type ERROR_VARIABLE err TYPE "${json}" method)
      if(type STREQUAL "STRING")
        string(JSON methods GET "${json}" method)
      elseif(type STREQUAL "ARRAY")
        string(JSON n LENGTH "${json}" method)
        if(n GREATER 0)
          math(EXPR last "${n} - 1")
          foreach(i RANGE ${last})
            string(JSON m GET "${json}" method ${i})
            list(APPEND methods "${m}")
          endforeach()
        endif()
      elseif(err AND NOT err MATCHES "not found")
        message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): CONFIG '${config}': ${err}")
      endif()
    endif()
  endif()
  list(LENGTH methods method_count)

  set(cache_args "")
  if(arg_CACHE_DIR)
    get_filename_component(cache_dir "${arg_CACHE_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
    set(cache_args --cache "${cache_dir}")
  endif()

  if(arg_OUTPUT_DIR)
    get_filename_component(out_dir "${arg_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  else()
    set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/${arg_TARGET}")
  endif()
  set(dep_dir "${CMAKE_CURRENT_BINARY_DIR}/slf_cook/${arg_TARGET}")
  file(MAKE_DIRECTORY "${dep_dir}")

  set(job_pool "")
  if(arg_JOB_POOL AND CMAKE_GENERATOR MATCHES "Ninja")
    set(job_pool JOB_POOL "${arg_JOB_POOL}")
  endif()

  # ---- one command per scene ----
  set(all_outputs "")
  set(stems "")
  foreach(scene_arg IN LISTS arg_SCENES)
    get_filename_component(scene "${scene_arg}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    if(NOT EXISTS "${scene}")
      message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): scene '${scene}' does not exist")
    endif()
    get_filename_component(stem "${scene}" NAME_WLE)
    get_filename_component(ext "${scene}" LAST_EXT)
    string(TOLOWER "${ext}" ext)
    if(stem IN_LIST stems)
      message(FATAL_ERROR "slf_cook_assets(${arg_TARGET}): two scenes named '${stem}': their outputs "
                          "would collide in ${out_dir}; cook them in separate calls with their own OUTPUT_DIR")
    endif()
    list(APPEND stems "${stem}")
    set(gltf_ext ".gltf")
    if(ext STREQUAL ".glb")
      set(gltf_ext ".glb")
    endif()

    set(bases "${stem}")
    if(method_count GREATER 1)
      set(bases "")
      foreach(m IN LISTS methods)
        string(TOLOWER "${m}" m)
        list(APPEND bases "${stem}.${m}")
      endforeach()
    endif()
    set(outputs "")
    foreach(base IN LISTS bases)
      list(APPEND outputs "${out_dir}/${base}.slf")
      if(write_gltf)
        list(APPEND outputs "${out_dir}/${base}${gltf_ext}")
      endif()
    endforeach()

    set(depfile "${dep_dir}/${stem}.d")
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${command} "${scene}" -o "${out_dir}" --depfile "${depfile}" ${config_args} ${cache_args} ${arg_OPTIONS}
      DEPENDS "${scene}" ${exe_depends} ${config_depends}
      DEPFILE "${depfile}"
      WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
      COMMENT "slf-cook ${scene_arg}"
      ${job_pool}
      VERBATIM)
    list(APPEND all_outputs ${outputs})
  endforeach()

  add_custom_target(${arg_TARGET} ALL DEPENDS ${all_outputs})
  if(arg_OUTPUTS_VAR)
    set(${arg_OUTPUTS_VAR} "${all_outputs}" PARENT_SCOPE)
  endif()
endfunction()

cmake_policy(POP)
