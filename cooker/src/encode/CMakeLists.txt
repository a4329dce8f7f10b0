# SPDX-License-Identifier: Apache-2.0
# Encoding (docs/codecs.md): the codec interface and its registry, one file pair per codec in
# codecs/, a plane at a time (encode_plane) and a whole object (encode_object).
target_sources(slf_cooker PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/codec.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codec_registry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/encode_plane.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/encode_object.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codecs/ceob.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codecs/ceob_anneal_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codecs/singular_bases.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codecs/cpca.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codecs/sh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codecs/ksvd.cpp
)
