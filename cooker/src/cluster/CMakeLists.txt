# SPDX-License-Identifier: Apache-2.0
# Clustering (the paper, Section 2): K-Means++ seeding and k-medians under the L1 norm.
target_sources(slf_cooker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/kmeans.cpp)
