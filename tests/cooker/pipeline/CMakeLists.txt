# SPDX-License-Identifier: Apache-2.0
target_sources(slf_cooker_tests PRIVATE pipeline_test.cpp)
