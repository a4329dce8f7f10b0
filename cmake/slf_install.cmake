# SPDX-License-Identifier: Apache-2.0
# Install rules, the CMake package (find_package(slfkit)), the pkg-config files and the Debian
# package (CPack). Layout under the prefix (docs/install.md):
#   bin/                                  slf-cook, slf-info, slf-eval, slf-render, slf-view
#   include/slf/...                       the public headers, slf/core/version.h generated
#   lib/                                  the libraries (static unless BUILD_SHARED_LIBS)
#   lib/cmake/slfkit/                     slfkitConfig.cmake, version file, targets, SlfCookAssets.cmake
#   lib/pkgconfig/                        slfkit-runtime.pc, slfkit-runtime-gl.pc
#   share/slfkit/shaders/                 the GLSL the runtime embeds (and slf_layout.h)
#   share/doc/slfkit/                     README, CHANGELOG, LICENSE, docs/
include(CMakePackageConfigHelpers)

set(SLFKIT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/slfkit)
set(SLFKIT_SHADER_DIR ${CMAKE_INSTALL_DATADIR}/slfkit/shaders)

# ---- libraries, one export set per component (slfkitConfig.cmake loads the ones asked for) ----
set(_slf_component_targets_runtime slf_runtime)
set(_slf_component_targets_cooker slf_import slf_image_io slf_cooker)
set(_slf_component_targets_runtime_gl slf_runtime_gl)
set(_slf_component_targets_view slf_view)
set(_slf_component_targets_editor slf_editor)
foreach(component runtime cooker runtime_gl view editor)
  # Shared builds: libslf_runtime.so.0.1 (0.x: minor versions may break the ABI).
  set_target_properties(${_slf_component_targets_${component}} PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  install(TARGETS ${_slf_component_targets_${component}} EXPORT slfkit-${component}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT slfkit-${component} NAMESPACE slfkit:: FILE slfkit-${component}-targets.cmake
          DESTINATION ${SLFKIT_CMAKE_DIR})
endforeach()

install(DIRECTORY runtime/include/ cooker/include/ runtime/gl/include/ runtime/gl/view/include/ editor/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/runtime/include/slf/core/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/slf/core)
install(DIRECTORY shaders/ DESTINATION ${SLFKIT_SHADER_DIR} PATTERN "test" EXCLUDE)

# ---- tools, exported as imported executables (slf_cook_assets() runs slfkit::slf-cook) ----
set(_slf_tools slf-cook slf-info slf-eval slf-render slf-view slf-editor)
install(TARGETS ${_slf_tools} EXPORT slfkit-tools RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT slfkit-tools NAMESPACE slfkit:: FILE slfkit-tools-targets.cmake DESTINATION ${SLFKIT_CMAKE_DIR})

# ---- the package: config, version (0.x: a minor version may break, so SameMinorVersion) ----
configure_package_config_file(cmake/package/slfkitConfig.cmake.in ${PROJECT_BINARY_DIR}/package-config/slfkitConfig.cmake
  INSTALL_DESTINATION ${SLFKIT_CMAKE_DIR} PATH_VARS SLFKIT_SHADER_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package-config/slfkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package-config/slfkitConfig.cmake ${PROJECT_BINARY_DIR}/package-config/slfkitConfigVersion.cmake
        cmake/slfkitSystemLibraries.cmake cmake/SlfCookAssets.cmake
        DESTINATION ${SLFKIT_CMAKE_DIR})

# ---- pkg-config: static libraries need their dependencies on the link line, shared ones not ----
if(BUILD_SHARED_LIBS)
  set(SLFKIT_PC_REQUIRES "")
  set(SLFKIT_PC_REQUIRES_PRIVATE " fmt libzstd libxxhash")
  set(SLFKIT_PC_GL_REQUIRES "")
  set(SLFKIT_PC_GL_REQUIRES_PRIVATE " egl fmt")
else()
  set(SLFKIT_PC_REQUIRES " fmt libzstd libxxhash")
  set(SLFKIT_PC_REQUIRES_PRIVATE "")
  set(SLFKIT_PC_GL_REQUIRES " egl fmt")
  set(SLFKIT_PC_GL_REQUIRES_PRIVATE "")
endif()
# Relocatable: the prefix is found from the .pc file's own folder, so a package installed
# anywhere (cmake --install --prefix, a .deb, an SDK unpacked in a project) works as it is.
file(RELATIVE_PATH SLFKIT_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
foreach(pc slfkit-runtime slfkit-runtime-gl)
  configure_file(cmake/package/${pc}.pc.in ${PROJECT_BINARY_DIR}/package-config/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/package-config/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

# ---- licence and docs ----
install(FILES LICENSE README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

# ---- Debian package: cpack -G DEB in the build folder (scripts/package) ----
set(CPACK_PACKAGE_NAME slfkit)
set(CPACK_PACKAGE_VENDOR "slfkit")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Precomputed surface light fields: cooker, GPU runtime and CMake package")
set(CPACK_PACKAGE_DESCRIPTION
    "Bakes glTF 2.0 scenes into surface light fields and compresses them (CEOB, CPCA, SH, K-SVD) into .slf assets; streams and decodes them in OpenGL 4.5. Tools slf-cook, slf-info, slf-eval, slf-render, slf-view, slf-editor; libraries, headers, shaders and find_package(slfkit).")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "slfkit developers <dev@slfkit.invalid>")
set(CPACK_DEBIAN_PACKAGE_SECTION libdevel)
# The shared libraries the tools load (libtbb12, libembree3-3, libglfw3, ...) come from
# dpkg-shlibdeps; the -dev packages are what find_package(slfkit) and the .pc files need.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "cmake (>= 3.25), pkg-config, libglm-dev, libfmt-dev, libzstd-dev, libxxhash-dev, libeigen3-dev, libtbb-dev, libembree-dev, nlohmann-json3-dev, libdraco-dev, libstb-dev, libtinyexr-dev, libepoxy-dev, libegl-dev, libimgui-dev")
# Headless rendering (slf-view --screenshot) needs an EGL vendor: Mesa's, or a GPU driver's.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libegl-mesa0, libgl1-mesa-dri")
include(CPack)
