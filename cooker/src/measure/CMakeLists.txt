# SPDX-License-Identifier: Apache-2.0
# Quality (docs/metrics.md): Eq. 5 and plain PSNR per plane and object, and per LOD level.
target_sources(slf_cooker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/metrics.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lod_metrics.cpp)
