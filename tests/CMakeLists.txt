find_package(GTest REQUIRED)
include(GoogleTest)

# The test bodies compile at -O1 in the release tree (a quarter less build time than -O3): the
# code they test is the release libraries', built at -O3 as the binary is.
add_compile_options($<$<CONFIG:Release>:-O1>)

# One ctest test PREFIX.NAME per DIR/NAME.test.js (node --test, against the release binary);
# extra arguments are test properties (e.g. RESOURCE_LOCK chromium). Without Node.js each test
# fails loudly rather than being skipped (scripts/install-deps.sh installs it).
find_program(PSPLAB_NODE node)
function(psplab_node_tests prefix dir)
  file(GLOB files CONFIGURE_DEPENDS ${dir}/*.test.js)
  foreach(file ${files})
    get_filename_component(name ${file} NAME)
    string(REGEX REPLACE "\\.test\\.js$" "" name ${name})
    if(PSPLAB_NODE)
      add_test(NAME ${prefix}.${name} COMMAND ${PSPLAB_NODE} --test ${file} WORKING_DIRECTORY ${dir})
    else()
      add_test(NAME ${prefix}.${name} COMMAND ${CMAKE_COMMAND} -E false)
    endif()
    set_tests_properties(${prefix}.${name} PROPERTIES TIMEOUT 600 ${ARGN}
      ENVIRONMENT "PSPLAB_BINARY=$<TARGET_FILE:psplab>;PSPLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()

add_subdirectory(web)     # browser tests of the dashboard (node --test + chromium)
add_subdirectory(docker)  # the Docker runtime stage, staged and run as a non-root user

# One test executable per source tree; one test file per source file inside it.
file(GLOB_RECURSE PSPLAB_ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
add_executable(engine_tests ${PSPLAB_ENGINE_TESTS})
target_link_libraries(engine_tests PRIVATE psplab_engine GTest::gtest_main psplab_warnings)
set_target_properties(engine_tests PROPERTIES UNITY_BUILD OFF)  # its files share helper names
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

# One test binary per server library, tests/server/<folder>/ (and tests/tools/bench_ws/), linking
# that library only: a test of a lower layer cannot reach an upper one, and only the crosscheck,
# report and cli tests link MuJoCo. The allocation test replaces the global operator new: its own
# binary.
#
# The suites of the threaded layers (PSPLAB_THREADED_LAYERS) carry the ctest label `threaded` and
# are what target `threaded_tests` builds: scripts/test.sh runs them under ThreadSanitizer (preset
# tsan) and ASan/UBSan (preset debug) as well, building nothing else. They run no `psplab` binary
# (they read only the source tree's assets), so they do not depend on it and a sanitizer tree does
# not build it; a threaded test that comes to run the binary must add the dependency and so test
# that preset's own sanitized build (cli/, report/ and crosscheck/ then build too).
set(PSPLAB_ALLOC_TEST ${CMAKE_CURRENT_SOURCE_DIR}/server/live/loop_core_alloc_test.cpp)
set(PSPLAB_THREADED_LAYERS live store net classroom)
# Suites whose files share file-local helper names (kPeriod, model(), run()): each file compiles
# alone, not in a unity batch.
set(PSPLAB_SEPARATE_TEST_FILES io batch cli)
function(psplab_layer_tests name dir library)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  list(REMOVE_ITEM sources ${PSPLAB_ALLOC_TEST})
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest_main psplab_warnings)
  target_compile_definitions(${name} PRIVATE
    PSPLAB_BINARY="$<TARGET_FILE:psplab>" PSPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  string(REGEX REPLACE "_tests$" "" layer ${name})
  if(layer IN_LIST PSPLAB_SEPARATE_TEST_FILES)
    set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  endif()
  if(layer IN_LIST PSPLAB_THREADED_LAYERS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "threaded")
  else()
    add_dependencies(${name} psplab)  # tests that run the binary or read its assets
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
foreach(layer io batch crosscheck report live store classroom net cli)
  psplab_layer_tests(${layer}_tests ${CMAKE_CURRENT_SOURCE_DIR}/server/${layer} psplab_${layer})
endforeach()
psplab_layer_tests(bench_ws_tests ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench_ws psplab_bench_ws)

add_executable(live_alloc_tests ${PSPLAB_ALLOC_TEST})
target_link_libraries(live_alloc_tests PRIVATE psplab_live GTest::gtest_main psplab_warnings)
# g++ 12 sees the replacement operators' malloc/free pair as a new/free mismatch once inlined.
target_compile_options(live_alloc_tests PRIVATE -Wno-mismatched-new-delete)
gtest_discover_tests(live_alloc_tests DISCOVERY_TIMEOUT 60)

# deploy/: the Kubernetes manifests (parsed with python3-yaml).
file(GLOB PSPLAB_DEPLOY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deploy/*.cpp)
add_executable(deploy_tests ${PSPLAB_DEPLOY_TESTS})
target_link_libraries(deploy_tests PRIVATE psplab_cli GTest::gtest_main psplab_warnings)  # serve's parsers
target_compile_definitions(deploy_tests PRIVATE PSPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(deploy_tests DISCOVERY_TIMEOUT 60)

# API tests: real `psplab serve` processes and real HTTP/WebSocket clients, one ctest test per
# tests/api/*.test.js. scripts/test.sh installs their npm packages (scripts/npm-ci.sh).
psplab_node_tests(api ${CMAKE_CURRENT_SOURCE_DIR}/api)

# docs/architecture.md's folder table names every source file in its folder's row
# (cmake/check_folder_table.cmake).
add_test(NAME docs.folder_table
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_folder_table.cmake)

# No C++ or JavaScript line is longer than .clang-format's 120 columns.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME style.line_length COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/style/line_length_test.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Every tracked .cpp/.hpp is as .clang-format has it (clang-format-14 --dry-run --Werror;
# `bash scripts/format.sh` rewrites them).
add_test(NAME style.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)

# ESLint (tools/lint: its pinned packages by scripts/npm-ci.sh tools/lint, its rules in
# eslint.config.js) finds nothing in the dashboard, the node tests and their tools.
if(PSPLAB_NODE)
  add_test(NAME style.eslint COMMAND ${PSPLAB_NODE} ${PROJECT_SOURCE_DIR}/tools/lint/node_modules/eslint/bin/eslint.js
    --config ${PROJECT_SOURCE_DIR}/tools/lint/eslint.config.js --max-warnings 0 .
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME style.eslint COMMAND ${CMAKE_COMMAND} -E false)
endif()

# What the sanitizer presets build (scripts/test.sh): the threaded layers' suites that exist.
add_custom_target(threaded_tests)
foreach(layer ${PSPLAB_THREADED_LAYERS})
  if(TARGET ${layer}_tests)
    add_dependencies(threaded_tests ${layer}_tests)
  endif()
endforeach()
