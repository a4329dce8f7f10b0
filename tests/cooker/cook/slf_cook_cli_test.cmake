# slf-cook end to end on a shared sample: cook, validate with slf-info, determinism across
# thread counts, the RawSlf cache on a re-run, and bad input leaving existing outputs intact.
# Run by CTest with -DSLF_COOK=<binary> -DSLF_INFO=<binary> -DWORK_DIR=<scratch> -DSAMPLES=<dir>.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
include(${CMAKE_CURRENT_LIST_DIR}/../../cli_expect.cmake)

set(scene "${SAMPLES}/BoxTextured/glTF/BoxTextured.gltf")
if(NOT EXISTS "${scene}")
  message(STATUS "skipped: ${scene} not found (the shared samples sit beside the repository)")
  return()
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

# Bad arguments and input: documented exit codes, existing outputs untouched.
expect_cli(2 "unknown method 'jpeg'" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --method jpeg)
expect_cli(2 "angular" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --angular 0x4)
expect_cli(2 "" COMMAND "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/a" --no-such-flag)
expect_cli(1 "missing.gltf" COMMAND "${SLF_COOK}" "${WORK_DIR}/missing.gltf" -o "${WORK_DIR}/a")
file(WRITE "${WORK_DIR}/bad.gltf" "{\"asset\": {\"version\": \"2.0\"}, \"buffers\": [{\"uri\": \"../../etc/passwd\", \"byteLength\": 4}]}")
expect_cli(1 "bad.gltf" COMMAND "${SLF_COOK}" "${WORK_DIR}/bad.gltf" -o "${WORK_DIR}/a")
file(SHA256 "${WORK_DIR}/a/BoxTextured.slf" after)
if(NOT ha STREQUAL after)
  message(FATAL_ERROR "a failed cook changed an existing output")
endif()
