# SPDX-License-Identifier: Apache-2.0
# What every stage shares: the cooker's error type and the cache folder's upkeep.
target_sources(slf_cooker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cook_error.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cache_folder.cpp)
