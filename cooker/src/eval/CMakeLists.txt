# SPDX-License-Identifier: Apache-2.0
# The research harness, off the production pipeline: the synthetic Figure 4 sphere, .npy input
# and the codec sweep behind slf-eval.
target_sources(slf_cooker PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/synthetic_fig4.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/npy_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/evaluation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/evaluate.cpp
)
