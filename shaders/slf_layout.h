/* SPDX-License-Identifier: Apache-2.0 */
/* The GPU layout of a surface light field, shared by C++ (runtime/gl, which uploads it) and
   GLSL (shaders/, which decode it): one definition, so the two can never disagree. Plain
   #defines only, valid in both languages. docs/runtime.md describes each resource.

   Per object, per plane p (0 Y, 1 Cb, 2 Cr):
     info SSBO         one uvec2 per HRDF: x = cluster | exemplar << 16, y = coefficient count
     coefficient SSBO  rank layers, dense: entry j * n + i is coefficient j of HRDF i, packed
                       as index (bits 0..15) | fp16 value (bits 16..31); a zero word past an
                       HRDF's count. LOD l reads the first ceil(t / 2^l) layers.
     dictionary A, B   sampler2DArray (R16F, linear filtering, clamped):
                       CEOB  A = U rows, width max(m1, m2) (column r < m1), height m1 (row
                             xi1), one layer per cluster * k + exemplar, then one layer per
                             cluster holding its mean (x = xi2 < m2, y = xi1; the padding
                             repeats column m2 - 1; zero where the cluster keeps none);
                             B = V likewise at m2, m2 x m2.
                       CPCA  A = the mean, m2 x m1 (x = xi2, y = xi1), one layer per cluster;
                             B = the basis, one m2 x m1 layer per cluster * k + component.
                       K-SVD A = the atoms, one m2 x m1 layer per cluster * K + atom.
                       SH    none (the basis is analytic).
   Per object: the sample lookup (texel mode: isampler2D R32I, width x height, the HRDF index
   or -1; vertex mode: a per-vertex attribute), and the object's uniform block. */
#ifndef SLF_LAYOUT_H
#define SLF_LAYOUT_H

#define SLF_METHOD_CEOB 0
#define SLF_METHOD_CPCA 1
#define SLF_METHOD_SH 2
#define SLF_METHOD_KSVD 3

/* CEOB coefficient indices on the GPU: (row << 8) | column, so m1 and m2 are at most 256. */
#define SLF_GPU_MAX_ANGULAR 256
#define SLF_CEOB_ROW_SHIFT 8
#define SLF_CEOB_COL_MASK 255

/* Shader storage buffer bindings. */
#define SLF_BINDING_INFO_Y 0
#define SLF_BINDING_INFO_CB 1
#define SLF_BINDING_INFO_CR 2
#define SLF_BINDING_COEFF_Y 3
#define SLF_BINDING_COEFF_CB 4
#define SLF_BINDING_COEFF_CR 5
#define SLF_BINDING_TEST_IN 6
#define SLF_BINDING_TEST_OUT 7

/* Texture units. */
#define SLF_UNIT_DICT_A_Y 0
#define SLF_UNIT_DICT_A_CB 1
#define SLF_UNIT_DICT_A_CR 2
#define SLF_UNIT_DICT_B_Y 3
#define SLF_UNIT_DICT_B_CB 4
#define SLF_UNIT_DICT_B_CR 5
#define SLF_UNIT_LOOKUP 6
#define SLF_UNIT_BASE_COLOR 7

/* Uniform blocks. */
#define SLF_UBO_OBJECT 0
#define SLF_UBO_SH 1

/* SH: bands 0..15, and the normalisation K_l^m as a table of 16 x 16 floats. */
#define SLF_SH_MAX_BAND 15

/* Debug views of the material shader (slf_material.frag, uniform slf_debug_view). */
#define SLF_VIEW_RADIANCE 0
#define SLF_VIEW_CLUSTER 1
#define SLF_VIEW_COEFFICIENTS 2
#define SLF_VIEW_LOD 3
#define SLF_VIEW_RESIDENCY 4

/* Texel modes: the texel's own HRDF, or the four nearest texels' HRDFs, bilinearly. */
#define SLF_TEXEL_NEAREST 0
#define SLF_TEXEL_BILINEAR 1

#endif
