# SPDX-License-Identifier: Apache-2.0
target_sources(slf_cooker PRIVATE cook.cpp cook_report.cpp cook_config.cpp cooked_gltf.cpp encoding_cache.cpp cluster_cache.cpp raw_slf_store.cpp
               target_search.cpp)
target_link_libraries(slf_cooker PRIVATE nlohmann_json::nlohmann_json)
