# SPDX-License-Identifier: Apache-2.0
# The bad-input corpus, end to end through the tools (CTest cooker.bad_inputs;
# docs/reliability.md): every case is a file (or flag) a user could feed slf-cook or slf-info,
# with the exit code and the message it must give. Each slf-cook case cooks into a folder that
# already holds a finished asset, which must come out byte for byte unchanged.
#   cmake -DSLF_COOK=<slf-cook> -DSLF_INFO=<slf-info> -DSOURCE_DIR=<slfkit> -DWORK_DIR=<scratch>
#         -P bad_inputs_test.cmake
# The files are generated here (nothing binary is checked in); the library-level tests of the
# same checks are in tests/cooker/import/gltf_hostile_test.cpp and tests/runtime/format/.
cmake_minimum_required(VERSION 3.25)
set(RUN_STEP_TEST bad_inputs_test)
include("${CMAKE_CURRENT_LIST_DIR}/../../cmake/run_step.cmake")
require(SLF_COOK SLF_INFO SOURCE_DIR WORK_DIR)
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

set(fast --method ceob --resolution 4 --angular 8x4 --clusters 2 --exemplars 2 --sparsity 4,2,2 --spp 4
         --lod-levels 1 --threads 2 --quiet)

# The previous asset every failing cook must leave alone: a triangle under the default sky.
set(tri_b64 "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA")       # (0,0,0) (1,0,0) (0,1,0)
set(nan_b64 "AADAfwAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA")       # (NaN,0,0) ...
set(flat_b64 "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAQAAAAAAAAAAA")      # collinear: zero area
# gltf(<buffer JSON> [accessor count] [extra top-level JSON]): a one-triangle scene.
function(gltf out buffer)
  set(count 3)
  if(ARGC GREATER 2)
    set(count ${ARGV2})
  endif()
  set(extra "")
  if(ARGC GREATER 3)
    set(extra ",${ARGV3}")
  endif()
  set(${out} "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"name\":\"Tri\"}],
\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],
\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":${count},\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]}],
\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],\"buffers\":[${buffer}]${extra}}" PARENT_SCOPE)
endfunction()
gltf(good "{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,${tri_b64}\"}")
file(WRITE "${WORK_DIR}/good/scene.gltf" "${good}")
run("the good scene" "${SLF_COOK}" "${WORK_DIR}/good/scene.gltf" -o "${WORK_DIR}/previous" ${fast})
file(SHA256 "${WORK_DIR}/previous/scene.slf" previous_slf)
file(SHA256 "${WORK_DIR}/previous/scene.gltf" previous_gltf)

# write_bytes(<path> <printf format>): CMake strings have no \x escapes; printf has.
function(write_bytes path format)
  get_filename_component(dir "${path}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  execute_process(COMMAND printf "${format}" OUTPUT_FILE "${path}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "bad_inputs_test: printf failed for ${path}")
  endif()
endfunction()

set(cases 0)
# cook_case(<name> <exit> <message regex> <scene file, relative to the case folder> [flags...]):
# the case's files are already under WORK_DIR/<name>/.
function(cook_case name code regex scene)
  set(out "${WORK_DIR}/${name}/out")
  file(COPY "${WORK_DIR}/previous/" DESTINATION "${out}")
  # The case's flags replace the same flags of ${fast} (given twice, CLI11 would refuse them
  # for that reason instead).
  set(flags ${fast})
  foreach(flag ${ARGN})
    if(flag MATCHES "^--")
      list(FIND flags "${flag}" at)
      if(at GREATER -1)
        math(EXPR value_at "${at} + 1")
        list(REMOVE_AT flags ${at} ${value_at})
      endif()
    endif()
  endforeach()
  execute_process(COMMAND "${SLF_COOK}" "${WORK_DIR}/${name}/${scene}" -o "${out}" ${flags} ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc EQUAL code)
    message(FATAL_ERROR "bad_inputs_test: ${name}: exit ${rc}, expected ${code}\nstderr: ${stderr}")
  endif()
  if(NOT stderr MATCHES "${regex}")
    message(FATAL_ERROR "bad_inputs_test: ${name}: the message does not match '${regex}':\n${stderr}")
  endif()
  file(SHA256 "${out}/scene.slf" slf)
  file(SHA256 "${out}/scene.gltf" g)
  if(NOT slf STREQUAL previous_slf OR NOT g STREQUAL previous_gltf)
    message(FATAL_ERROR "bad_inputs_test: ${name}: the previous asset in ${out} was changed")
  endif()
  math(EXPR n "${cases} + 1")
  set(cases ${n} PARENT_SCOPE)
  string(STRIP "${stderr}" stderr)
  message(STATUS "  ${name}: exit ${rc}: ${stderr}")
endfunction()
# scene_case(<name> <exit> <regex> <glTF text> [flags...]): writes it as scene.gltf and cooks it.
function(scene_case name code regex text)
  file(WRITE "${WORK_DIR}/${name}/scene.gltf" "${text}")
  cook_case(${name} ${code} "${regex}" scene.gltf ${ARGN})
  set(cases ${cases} PARENT_SCOPE)
endfunction()

# ---- malformed files ----
file(WRITE "${WORK_DIR}/empty/scene.gltf" "")
cook_case(empty 1 "scene.gltf" scene.gltf)
string(SUBSTRING "${good}" 0 120 truncated)
scene_case(truncated_json 1 "scene.gltf.*(JSON|parse|json)" "${truncated}")
write_bytes("${WORK_DIR}/garbage/scene.gltf" "\\001\\002garbage\\177 not a glTF at all")
cook_case(garbage 1 "scene.gltf" scene.gltf)
scene_case(not_an_object 1 "scene.gltf" "[1, 2, 3]")
write_bytes("${WORK_DIR}/glb_wrong_magic/scene.glb" "glTX\\x02\\x00\\x00\\x00\\x20\\x00\\x00\\x00")
cook_case(glb_wrong_magic 1 "scene.glb" scene.glb)
write_bytes("${WORK_DIR}/glb_truncated/scene.glb" "glTF\\x02\\x00\\x00\\x00")
cook_case(glb_truncated 1 "scene.glb" scene.glb)
# A GLB header that declares 4 GiB - 1 of file: refused before anything is read or allocated.
write_bytes("${WORK_DIR}/glb_huge_length/scene.glb" "glTF\\x02\\x00\\x00\\x00\\xff\\xff\\xff\\xff\\x10\\x00\\x00\\x00JSON{}")
cook_case(glb_huge_length 1 "scene.glb" scene.glb)

# ---- counts and sizes that would allocate terabytes ----
gltf(text "{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,${tri_b64}\"}" 1099511627776)
scene_case(accessor_count_terabyte 1 "accessor" "${text}")
gltf(text "{\"byteLength\":1000000000000000,\"uri\":\"data:application/octet-stream;base64,${tri_b64}\"}")
scene_case(buffer_length_petabyte 1 "[Bb]uffer" "${text}")
gltf(text "{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,${tri_b64}\"}" 3
     "\"images\":[{\"uri\":\"huge.png\"}],\"textures\":[{\"source\":0}]")
# A PNG whose header claims 100000 x 100000 pixels (40 GB decoded).
write_bytes("${WORK_DIR}/image_huge_dimensions/huge.png"
  "\\x89PNG\\r\\n\\x1a\\n\\x00\\x00\\x00\\x0dIHDR\\x00\\x01\\x86\\xa0\\x00\\x01\\x86\\xa0\\x08\\x06\\x00\\x00\\x00\\x00\\x00\\x00\\x00")
scene_case(image_huge_dimensions 1 "huge.png.*(dimension|large|limit|exceed)" "${text}")

# ---- data ----
gltf(text "{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,${nan_b64}\"}")
scene_case(nan_positions 1 "nothing to cook.*1 dropped for NaN" "${text}")
gltf(text "{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,${flat_b64}\"}")
scene_case(zero_area_triangle 1 "nothing to cook" "${text}")
gltf(text "{\"byteLength\":36,\"uri\":\"missing.bin\"}")
scene_case(missing_buffer 1 "missing.bin" "${text}")
gltf(text "{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,AAAA\"}")
scene_case(data_uri_shorter_than_declared 1 "[Bb]uffer" "${text}")

# ---- Draco streams that lie about their size (the Box sample's Draco variant) ----
set(draco "${SOURCE_DIR}/tests/data/gltf-samples/Box/glTF-Draco")
file(READ "${draco}/Box.gltf" box)
function(draco_case name gltf_text bin_bytes code regex)
  file(WRITE "${WORK_DIR}/${name}/scene.gltf" "${gltf_text}")
  file(READ "${draco}/Box.bin" bin HEX)
  math(EXPR hex_chars "${bin_bytes} * 2")
  string(SUBSTRING "${bin}" 0 ${hex_chars} bin)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "\\\\x\\1" bin "${bin}")
  write_bytes("${WORK_DIR}/${name}/Box.bin" "${bin}")
  cook_case(${name} ${code} "${regex}" scene.gltf)
  set(cases ${cases} PARENT_SCOPE)
endfunction()
string(REPLACE "\"byteLength\": 118" "\"byteLength\": 4000" text "${box}")
draco_case(draco_view_past_its_buffer "${text}" 120 1 "bufferView 0: byteOffset 0 \\+ byteLength 4000 exceeds buffer 0")
string(REPLACE "\"byteLength\": 118" "\"byteLength\": 40" text "${box}")
draco_case(draco_stream_cut_short "${text}" 120 1 "Draco decode failed")
draco_case(draco_buffer_file_shorter "${box}" 60 1 "Box.bin.*but got 60")

# A data URI bomb: a buffer of 70 MB of base64 in the JSON, over the 64 MiB JSON cap.
string(REPEAT "AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA" 16 block)
string(REPEAT "${block}" 46000 bomb)
gltf(text "{\"byteLength\":52992000,\"uri\":\"data:application/octet-stream;base64,${bomb}\"}")
unset(bomb)
scene_case(data_uri_bomb 1 "over the cap max_json_bytes" "${text}")
unset(text)

# ---- hostile URIs ----
file(WRITE "${WORK_DIR}/secret.bin" "outside the scene folder: never read")
foreach(uri_case "absolute;/etc/hostname" "dotdot;../secret.bin" "percent;%2e%2e/secret.bin"
                 "scheme;file:///etc/hostname" "backslash;..\\\\secret.bin")
  list(GET uri_case 0 name)
  list(GET uri_case 1 uri)
  gltf(text "{\"byteLength\":36,\"uri\":\"${uri}\"}")
  scene_case(uri_${name} 1 "URI .*(leaves the scene folder|absolute path|scheme|backslash)" "${text}")
endforeach()
string(REPEAT "a" 10000 long)
gltf(text "{\"byteLength\":36,\"uri\":\"${long}.bin\"}")
scene_case(uri_very_long 1 "scene.gltf" "${text}")
file(MAKE_DIRECTORY "${WORK_DIR}/uri_symlink_out")
file(CREATE_LINK "${WORK_DIR}/secret.bin" "${WORK_DIR}/uri_symlink_out/link.bin" SYMBOLIC)
gltf(text "{\"byteLength\":36,\"uri\":\"link.bin\"}")
scene_case(uri_symlink_out 1 "link.bin.*outside" "${text}")

# ---- invalid parameters (exit 2, the flag named) ----
foreach(param_case "clusters_zero;--clusters;0;--clusters: 0 is out of range"
                   "sparsity_over_m1m2;--sparsity;64,2,2;object 'Tri': Y plane: CEOB: t = 64 coefficients is out of range"
                   "error_negative;--error;-0.5;--error: -0.5 is out of range"
                   "angular_zero;--angular;0x4;--angular: '0x4' is not m1xm2"
                   "resolution_negative;--resolution;-8;--resolution: -8 is out of range"
                   "spp_zero;--spp;0;--spp: 0 is out of range")
  list(GET param_case 0 name)
  list(GET param_case 1 flag)
  list(GET param_case 2 value)
  list(GET param_case 3 key)
  file(WRITE "${WORK_DIR}/${name}/scene.gltf" "${good}")
  cook_case(${name} 2 "${key}" scene.gltf ${flag} ${value})
endforeach()

# ---- .slf files through slf-info --validate (exit 1, a numbered diagnostic) ----
file(READ "${WORK_DIR}/previous/scene.slf" slf_hex HEX)
string(LENGTH "${slf_hex}" hex_len)
function(slf_case name regex hex)
  set(path "${WORK_DIR}/slf_${name}.slf")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "\\\\x\\1" escaped "${hex}")
  write_bytes("${path}" "${escaped}")
  execute_process(COMMAND "${SLF_INFO}" "${path}" --validate RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR NOT "${out}${err}" MATCHES "${regex}")
    message(FATAL_ERROR "bad_inputs_test: slf ${name}: exit ${rc}, expected 1 and '${regex}':\n${out}${err}")
  endif()
  math(EXPR n "${cases} + 1")
  set(cases ${n} PARENT_SCOPE)
  string(REGEX MATCH "SLF[0-9]+[^\n]*" first "${out}${err}")
  message(STATUS "  slf_${name}: exit 1: ${first}")
endfunction()
math(EXPR half "${hex_len} / 4 * 2")
string(SUBSTRING "${slf_hex}" 0 ${half} h)
slf_case(truncated "SLF[0-9]+" "${h}")
string(SUBSTRING "${slf_hex}" 2 -1 h)
slf_case(wrong_magic "SLF[0-9]+" "00${h}")
slf_case(empty "SLF[0-9]+" "")
slf_case(garbage "SLF[0-9]+" "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef")
# One byte flipped in the middle: a section (or the header) checksum catches it.
math(EXPR mid "${hex_len} / 4 * 2")
string(SUBSTRING "${slf_hex}" 0 ${mid} a)
math(EXPR rest "${mid} + 2")
string(SUBSTRING "${slf_hex}" ${rest} -1 b)
string(SUBSTRING "${slf_hex}" ${mid} 2 byte)
if(byte STREQUAL "ff")
  set(flipped "00")
else()
  set(flipped "ff")
endif()
slf_case(flipped_byte "SLF[0-9]+" "${a}${flipped}${b}")

message(STATUS "bad_inputs_test: ${cases} bad inputs, each refused with its exit code and message, no output touched")
