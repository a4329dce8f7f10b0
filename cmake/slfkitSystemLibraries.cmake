# SPDX-License-Identifier: Apache-2.0
# The system libraries slfkit links that ship no CMake package of their own on Debian 12, as
# imported targets of fixed names. The build (cmake/slf_dependencies.cmake) and the installed
# package (slfkitConfig.cmake) both create them here, so the exported targets, which name them
# in their link interfaces, find the same targets in a consumer's project.
#
#   slfkit_system_library(<name> <found variable>)
#
# <name>: zstd, xxhash, draco, stb, epoxy, egl, imgui (pkg-config modules, target PkgConfig::slf_<name>)
# or tinyexr (no .pc file: found as a library, target slf_tinyexr). Sets <found variable> to TRUE
# or FALSE; never fails by itself, so the caller decides how to report it.

include_guard(GLOBAL)

function(slfkit_system_library name found_var)
  set(modules zstd libzstd xxhash libxxhash draco draco stb stb epoxy epoxy egl egl imgui imgui)
  if(name STREQUAL "tinyexr")
    if(NOT TARGET slf_tinyexr)
      find_library(SLFKIT_TINYEXR_LIBRARY tinyexr DOC "tinyexr (Debian: libtinyexr-dev)")
      if(SLFKIT_TINYEXR_LIBRARY)
        add_library(slf_tinyexr UNKNOWN IMPORTED GLOBAL)
        set_target_properties(slf_tinyexr PROPERTIES IMPORTED_LOCATION "${SLFKIT_TINYEXR_LIBRARY}")
      endif()
    endif()
    if(TARGET slf_tinyexr)
      set(${found_var} TRUE PARENT_SCOPE)
    else()
      set(${found_var} FALSE PARENT_SCOPE)
    endif()
    return()
  endif()
  list(FIND modules "${name}" at)
  if(at LESS 0)
    message(FATAL_ERROR "slfkit_system_library: unknown library '${name}'")
  endif()
  math(EXPR at "${at} + 1")
  list(GET modules ${at} module)
  if(NOT TARGET PkgConfig::slf_${name})
    find_package(PkgConfig QUIET)
    if(PKG_CONFIG_FOUND)
      pkg_check_modules(slf_${name} QUIET IMPORTED_TARGET GLOBAL ${module})
    endif()
  endif()
  if(TARGET PkgConfig::slf_${name})
    set(${found_var} TRUE PARENT_SCOPE)
  else()
    set(${found_var} FALSE PARENT_SCOPE)
  endif()
endfunction()
