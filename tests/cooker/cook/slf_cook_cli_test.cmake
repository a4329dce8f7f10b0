# SPDX-License-Identifier: Apache-2.0
# slf-cook end to end on a shared sample: cook, validate with slf-info, determinism across
# thread counts, the RawSlf cache on a re-run, and bad input leaving existing outputs intact.
# Run by CTest with -DSLF_COOK=<binary> -DSLF_INFO=<binary> -DWORK_DIR=<scratch> -DSAMPLES=<dir>.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
include(${CMAKE_CURRENT_LIST_DIR}/../../cli_expect.cmake)

set(scene "${SAMPLES}/BoxTextured/glTF/BoxTextured.gltf")
if(NOT EXISTS "${scene}")
  message(FATAL_ERROR "${scene} not found: the samples are part of the repository (tests/data/gltf-samples)")
endif()
set(common --resolution 8 --angular 16x8 --spp 16 --clusters 4 --exemplars 4 --sparsity 8,4,4 --quiet)

expect_cli(0 "wrote" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" ${common} --threads 1
           --cache "${WORK_DIR}/cache" --report "${WORK_DIR}/report.json")
expect_cli(0 "valid" COMMAND "${SLF_INFO}" "${WORK_DIR}/a/BoxTextured.slf" --validate)
file(READ "${WORK_DIR}/report.json" report)
if(NOT report MATCHES "\"psnr_eq5\"")
  message(FATAL_ERROR "the JSON report lacks metrics: ${report}")
endif()

# Same inputs, two threads: byte-identical asset; the bake comes from the cache.
expect_cli(0 "cached" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/b" ${common} --threads 2
           --cache "${WORK_DIR}/cache")
file(SHA256 "${WORK_DIR}/a/BoxTextured.slf" ha)
file(SHA256 "${WORK_DIR}/b/BoxTextured.slf" hb)
if(NOT ha STREQUAL hb)
  message(FATAL_ERROR "1 and 2 threads (with the cache) gave different assets")
endif()

# The cooked scene references the asset; the depfile lists what the cook read.
expect_cli(0 "wrote" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/d" ${common} --depfile "${WORK_DIR}/d.d")
file(READ "${WORK_DIR}/d/BoxTextured.gltf" cooked)
if(NOT cooked MATCHES "SLFKIT_surface_light_field" OR NOT EXISTS "${WORK_DIR}/d/BoxTextured0.bin")
  message(FATAL_ERROR "the cooked glTF lacks the extension or its buffer: ${cooked}")
endif()
file(READ "${WORK_DIR}/d.d" dep)
if(NOT dep MATCHES "BoxTextured.slf:" OR NOT dep MATCHES "BoxTextured0.bin" OR NOT dep MATCHES "CesiumLogoFlat.png")
  message(FATAL_ERROR "the depfile lacks the scene's files: ${dep}")
endif()

# The target mode: a target no trial meets warns and exits 0; with --require-target it exits 5,
# naming the object, after writing the closest trial; a met target exits 0 either way.
expect_cli(0 "target PSNR 150 dB not reached" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/t" ${common}
           --cache "${WORK_DIR}/cache" --target-psnr 150)
file(REMOVE_RECURSE "${WORK_DIR}/t")
expect_cli(5 "slf-cook: error: [^\n]*BoxTextured.gltf: --require-target: 1 of the cook's encodings missed the target: 'Mesh' \\(ceob\\)"
           COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/t" ${common} --cache "${WORK_DIR}/cache" --target-psnr 150
           --require-target --report "${WORK_DIR}/t.json")
if(NOT EXISTS "${WORK_DIR}/t/BoxTextured.slf" OR NOT EXISTS "${WORK_DIR}/t.json")
  message(FATAL_ERROR "--require-target did not write the closest trial and the report before failing")
endif()
file(READ "${WORK_DIR}/t.json" report)
if(NOT report MATCHES "\"met\": false")
  message(FATAL_ERROR "the report of a missed target does not say so: ${report}")
endif()
expect_cli(0 "wrote" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/t" ${common} --cache "${WORK_DIR}/cache"
           --target-psnr 1 --require-target)

# A cache limit: the cook reports the folder's size after keeping it within the limit; without a
# cache folder the limit is refused.
expect_cli(0 "cache: [0-9]+ entries, [0-9.]+ MiB" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/t" ${common}
           --cache "${WORK_DIR}/cache" --cache-limit 4096)
expect_cli(2 "^slf-cook: error: command line: --cache-limit: a cache limit needs a cache folder" COMMAND "${SLF_COOK}"
           "${scene}" -o "${WORK_DIR}/t" ${common} --cache-limit 64)

# A config with flags on top; per-object overrides; every bad key named with its file.
file(WRITE "${WORK_DIR}/cook.json" "{\"clusters\": 2, \"sparsity\": [6, 3, 3], \"objects\": {\"Mesh\": {\"clusters\": 3}}}")
expect_cli(0 "Mesh +[0-9]+ ceob +3 " COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/e" --config "${WORK_DIR}/cook.json"
           --angular 16x8 --spp 8 --exemplars 4 --report "${WORK_DIR}/e.json")
file(READ "${WORK_DIR}/e.json" report)
if(NOT report MATCHES "\"clusters\": 3" OR NOT report MATCHES "\"sparsity\": \\[\n *6,")
  message(FATAL_ERROR "the config or its per-object override was not applied: ${report}")
endif()
file(WRITE "${WORK_DIR}/typo.json" "{\"clusters\": 2, \"objects\": {\"Mesh\": {\"resolutoin\": 6}}}")
expect_cli(2 "^slf-cook: error: [^\n]*typo.json: objects.Mesh.resolutoin: unknown key" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --config "${WORK_DIR}/typo.json")
file(WRITE "${WORK_DIR}/nosuch.json" "{\"objects\": {\"Floor\": {\"spp\": 6}}}")
expect_cli(2 "nosuch.json: objects.Floor: no object of that name in the scene \\(objects: 'Mesh'\\)" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --config "${WORK_DIR}/nosuch.json")
file(WRITE "${WORK_DIR}/broken.json" "{\"clusters\": 2,, }")
expect_cli(2 "broken.json: byte [0-9]+: invalid JSON" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --config "${WORK_DIR}/broken.json")
file(WRITE "${WORK_DIR}/range.json" "{\"sparsity\": [6, 0, 3]}")
expect_cli(2 "range.json: sparsity\\[1\\]: 0 is out of range \\[1, 65536\\]" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --config "${WORK_DIR}/range.json")
# Flags go through the same validator as the config: the same message, naming the flag.
expect_cli(2 "command line: --sparsity\\[1\\]: 0 is out of range \\[1, 65536\\]" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --sparsity 6,0,3)
file(WRITE "${WORK_DIR}/lod.json" "{\"lod_levels\": 99}")
expect_cli(2 "lod.json: lod_levels: 99 is out of range \\[1, 17\\]" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --config "${WORK_DIR}/lod.json")
expect_cli(2 "command line: --lod-levels: 99 is out of range \\[1, 17\\]" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --lod-levels 99)
expect_cli(3 "missing.json: cannot read" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --config "${WORK_DIR}/missing.json")

# Bad arguments and input: documented exit codes, existing outputs untouched.
expect_cli(2 "unknown method 'jpeg'" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --method jpeg)
expect_cli(2 "command line: --angular: '0x4'" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --angular 0x4)
expect_cli(2 "slf-cook: error: command line: " COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --no-such-flag)
expect_cli(2 "--output" COMMAND "${SLF_COOK}" "${scene}")
expect_cli(1 "slf-cook: error: [^\n]*missing.gltf: cannot open" COMMAND "${SLF_COOK}" "${WORK_DIR}/missing.gltf" -o "${WORK_DIR}/a")
file(WRITE "${WORK_DIR}/bad.gltf" "{\"asset\": {\"version\": \"2.0\"}, \"buffers\": [{\"uri\": \"../../etc/passwd\", \"byteLength\": 4}]}")
expect_cli(1 "bad.gltf: buffer 0: URI '../../etc/passwd'[^\n]*leaves the scene folder" COMMAND "${SLF_COOK}" "${WORK_DIR}/bad.gltf" -o "${WORK_DIR}/a")
file(WRITE "${WORK_DIR}/unsupported.gltf" "{\"asset\": {\"version\": \"2.0\"}, \"extensionsRequired\": [\"KHR_materials_transmission\"]}")
expect_cli(1 "unsupported.gltf: [^\n]*KHR_materials_transmission" COMMAND "${SLF_COOK}" "${WORK_DIR}/unsupported.gltf" -o "${WORK_DIR}/a")
file(SHA256 "${WORK_DIR}/a/BoxTextured.slf" after)
if(NOT ha STREQUAL after)
  message(FATAL_ERROR "a failed cook changed an existing output")
endif()

# The bundled content scene, every method: each asset validates.
set(content "${SOURCE_DIR}/content/cornell_metals/cornell_metals.gltf")
expect_cli(0 "wrote" COMMAND "${SLF_COOK}" "${content}" -o "${WORK_DIR}/content" --method ceob,cpca,sh,ksvd
           --resolution 4 --angular 8x4 --spp 8 --clusters 2 --exemplars 8 --sparsity 8,4,4 --lod-levels 2 --quiet)
foreach(method ceob cpca sh ksvd)
  expect_cli(0 "valid" COMMAND "${SLF_INFO}" "${WORK_DIR}/content/cornell_metals.${method}.slf" --validate)
  if(NOT EXISTS "${WORK_DIR}/content/cornell_metals.${method}.gltf")
    message(FATAL_ERROR "no cooked glTF for ${method}")
  endif()
endforeach()

# Ctrl-C: SIGINT a long cook; it exits 130 and leaves the existing outputs and no temporaries.
file(SHA256 "${WORK_DIR}/content/cornell_metals.ceob.slf" before)
execute_process(COMMAND sh -c "\"$0\" \"$1\" -o \"$2\" --method ceob,cpca,sh,ksvd --resolution 64 --spp 1024 --quiet & pid=$!; sleep 1; kill -INT $pid; wait $pid"
                        "${SLF_COOK}" "${content}" "${WORK_DIR}/content"
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT rc EQUAL 130 OR NOT err MATCHES "cancelled; no output written")
  message(FATAL_ERROR "SIGINT: exit ${rc}, expected 130\nstdout: ${out}\nstderr: ${err}")
endif()
file(SHA256 "${WORK_DIR}/content/cornell_metals.ceob.slf" after)
file(GLOB temporaries "${WORK_DIR}/content/.*tmp*")
if(NOT before STREQUAL after OR temporaries)
  message(FATAL_ERROR "a cancelled cook changed an output or left temporaries: ${temporaries}")
endif()
