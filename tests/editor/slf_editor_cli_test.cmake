# SPDX-License-Identifier: Apache-2.0
# slf-editor's scripted headless run: a script of setting and view changes, then the compare
# view saved as PNG and the statistics as JSON. Checks that the views are drawn and differ where
# the methods differ, that the statistics are what slf-cook reports for the same settings (the
# state the editor saved, given to slf-cook --config), that frame times are reported, and that an
# invalid step fails with exit 2 and a message naming the step and the key.
include(${RUN_STEP})
set(RUN_STEP_TEST "slf_editor_cli")
require(SLF_EDITOR SLF_COOK WORK_DIR SCENE)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
file(WRITE ${WORK_DIR}/cook.json [=[
{ "clusters": 2, "exemplars": 4, "sparsity": [4, 2, 2], "angular": "8x4", "resolution": 8, "spp": 8, "lod_levels": 2 }
]=])
file(WRITE ${WORK_DIR}/script.json [=[
[
  { "clusters": 3, "sparsity": [6, 3, 2], "objects": { "Sphere": { "error": 0.001 } } },
  { "error_view": "heat_map" },
  { "error_view": "off", "camera": { "yaw": 0.2, "zoom": 1.1 } },
  { "objects": { "Ground": { "target_psnr": 50 } } }
]
]=])
run("scripted run" ${SLF_EDITOR} ${SCENE} --config ${WORK_DIR}/cook.json --work ${WORK_DIR}/work --views ceob,cpca,sh,reference
    --size 96x64 --reference-spp 4 --script ${WORK_DIR}/script.json --screenshot ${WORK_DIR}/compare.png --stats ${WORK_DIR}/stats.json)
message(STATUS "${out}")
foreach(step "open: settled" "step 1: settled" "step 3: settled" "step 4: settled" "wrote ${WORK_DIR}/compare.png")
  string(FIND "${out}" "${step}" at)
  if(at LESS 0)
    message(FATAL_ERROR "slf_editor_cli: the run did not report '${step}':\n${out}")
  endif()
endforeach()
file(SIZE ${WORK_DIR}/compare.png png_bytes)
if(png_bytes LESS 1000)
  message(FATAL_ERROR "slf_editor_cli: compare.png has only ${png_bytes} bytes")
endif()

file(READ ${WORK_DIR}/stats.json stats)
string(JSON ok GET "${stats}" ok)
string(JSON views LENGTH "${stats}" views)
if(NOT ok OR NOT views EQUAL 4)
  message(FATAL_ERROR "slf_editor_cli: ok = ${ok}, ${views} views:\n${stats}")
endif()
# Drawn: every view has light in it. Different: every pair of method views differs.
foreach(i 0 1 2 3)
  string(JSON mean GET "${stats}" views ${i} mean_luminance)
  if(NOT mean GREATER 0.0001)
    message(FATAL_ERROR "slf_editor_cli: view ${i} is blank (mean luminance ${mean})")
  endif()
endforeach()
foreach(pair "0;1" "0;2" "1;2" "0;3")
  list(GET pair 0 a)
  list(GET pair 1 b)
  string(JSON d GET "${stats}" view_differences ${a} ${b})
  if(NOT d GREATER 0.000001)
    message(FATAL_ERROR "slf_editor_cli: views ${a} and ${b} are the same image (mean difference ${d})")
  endif()
endforeach()
string(JSON frames GET "${stats}" frame_times frames)
string(JSON p95 GET "${stats}" frame_times p95_ms)
if(frames LESS 10)
  message(FATAL_ERROR "slf_editor_cli: only ${frames} frames timed")
endif()
message(STATUS "slf_editor_cli: ${frames} frames, p95 ${p95} ms")

# The target mode (step 4): the Ground's CEOB and CPCA encodings were searched to at least
# 50 dB; SH cannot reach it, and says so. slf-cook below reproduces the same bytes from the
# saved state, which holds the target, not the values found.
foreach(check "0;true" "1;true" "2;false")
  list(GET check 0 v)
  list(GET check 1 want)
  string(JSON met GET "${stats}" views ${v} objects 1 target met)
  string(JSON trials GET "${stats}" views ${v} objects 1 target trials)
  string(JSON psnr GET "${stats}" views ${v} objects 1 psnr_eq5_rgb)
  # CMake reads JSON booleans as ON / OFF.
  if((met AND NOT want) OR (want AND NOT met) OR trials LESS 1)
    message(FATAL_ERROR "slf_editor_cli: view ${v}: target met = ${met} after ${trials} trials at ${psnr} dB, expected ${want}")
  endif()
  if(want AND psnr LESS 50)
    message(FATAL_ERROR "slf_editor_cli: view ${v}: the target of 50 dB is met at ${psnr} dB")
  endif()
  string(JSON sphere_target ERROR_VARIABLE none GET "${stats}" views ${v} objects 0 target)
  if(NOT none)
    message(FATAL_ERROR "slf_editor_cli: view ${v}: the Sphere has a target it was not given")
  endif()
endforeach()
file(READ ${WORK_DIR}/work/editor-state.json state)
string(JSON saved GET "${state}" objects Ground target_psnr)
if(NOT saved EQUAL 50)
  message(FATAL_ERROR "slf_editor_cli: the saved state lost the target:\n${state}")
endif()

# The same settings through slf-cook: the state the editor saved is a cook config.
run("slf-cook with the editor's settings" ${SLF_COOK} ${SCENE} --config ${WORK_DIR}/work/editor-state.json --method ceob cpca sh
    -o ${WORK_DIR}/cooked --report ${WORK_DIR}/report.json --quiet)
file(READ ${WORK_DIR}/report.json report)
string(JSON objects LENGTH "${report}" objects)
foreach(m 0 1 2)
  string(JSON method GET "${stats}" views ${m} source)
  string(JSON editor_bytes GET "${stats}" views ${m} bytes)
  set(cook_bytes 0)
  math(EXPR last "${objects} - 1")
  foreach(o RANGE ${last})
    string(JSON name GET "${report}" objects ${o} name)
    string(JSON b GET "${report}" objects ${o} encodings ${m} bytes)
    string(JSON cook_method GET "${report}" objects ${o} encodings ${m} method)
    string(JSON cook_psnr GET "${report}" objects ${o} encodings ${m} rgb psnr_eq5)
    string(JSON editor_psnr GET "${stats}" views ${m} objects ${o} psnr_eq5_rgb)
    string(JSON editor_name GET "${stats}" views ${m} objects ${o} name)
    if(NOT cook_method STREQUAL method OR NOT editor_name STREQUAL name)
      message(FATAL_ERROR "slf_editor_cli: report order differs: ${cook_method}/${name} vs ${method}/${editor_name}")
    endif()
    math(EXPR cook_bytes "${cook_bytes} + ${b}")
    # Both print the same double; compare as text to 6 digits.
    string(SUBSTRING "${cook_psnr}" 0 7 cp)
    string(SUBSTRING "${editor_psnr}" 0 7 ep)
    if(NOT cp STREQUAL ep)
      message(FATAL_ERROR "slf_editor_cli: ${method} ${name}: the editor says ${editor_psnr} dB, slf-cook ${cook_psnr} dB")
    endif()
  endforeach()
  if(NOT cook_bytes EQUAL editor_bytes)
    message(FATAL_ERROR "slf_editor_cli: ${method}: the editor says ${editor_bytes} bytes, slf-cook ${cook_bytes}")
  endif()
  message(STATUS "slf_editor_cli: ${method}: ${editor_bytes} bytes in the editor and in slf-cook")
endforeach()

# A cooked glTF opens like its source (it is a complete scene) and gives the same encodings.
run("open the cooked glTF" ${SLF_EDITOR} ${WORK_DIR}/cooked/fig4_alpha_0_05.cpca.gltf --config ${WORK_DIR}/work/editor-state.json
    --work ${WORK_DIR}/cooked-work --views cpca --size 32x32 --reference-spp 1 --stats ${WORK_DIR}/cooked-stats.json)
file(READ ${WORK_DIR}/cooked-stats.json cooked_stats)
string(JSON cooked_bytes GET "${cooked_stats}" views 0 bytes)
string(JSON source_bytes GET "${stats}" views 1 bytes)
if(NOT cooked_bytes EQUAL source_bytes)
  message(FATAL_ERROR "slf_editor_cli: the cooked glTF encodes to ${cooked_bytes} bytes of CPCA, its source to ${source_bytes}")
endif()

# An invalid step: exit 2, naming the script, the step and the key; no screenshot written.
file(WRITE ${WORK_DIR}/bad.json [=[ [ { "views": ["cpca"] }, { "clusters": 0 } ] ]=])
execute_process(COMMAND ${SLF_EDITOR} ${SCENE} --config ${WORK_DIR}/cook.json --work ${WORK_DIR}/work --views cpca --size 32x32
                --reference-spp 1 --script ${WORK_DIR}/bad.json --screenshot ${WORK_DIR}/bad.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 2 OR NOT e MATCHES "bad.json: step 2: clusters: 0 is out of range" OR EXISTS ${WORK_DIR}/bad.png)
  message(FATAL_ERROR "slf_editor_cli: the invalid step gave exit ${rc}:\n${e}")
endif()
execute_process(COMMAND ${SLF_EDITOR} ${SCENE} --work ${WORK_DIR}/work --views cpca,nonsense --script ${WORK_DIR}/bad.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 2 OR NOT e MATCHES "nonsense")
  message(FATAL_ERROR "slf_editor_cli: a bad --views gave exit ${rc}:\n${e}")
endif()
