# psplab_fuzz: libFuzzer + ASan/UBSan over every JSON entry point (preset "fuzz", clang 14).
# Only the engine and the JSON boundary sources are built here, so CI does not build the whole
# tree twice with sanitizers. The preset compiles everything with -fsanitize=address,undefined;
# only the boundary sources below get libFuzzer's coverage instrumentation (in the engine's
# numeric loops it would cost more time than its feedback is worth), and the target links
# libFuzzer's main.
add_executable(psplab_fuzz
  json_boundary_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/server/io/action_json.cpp
  ${PROJECT_SOURCE_DIR}/server/io/checkpoint_json.cpp
  ${PROJECT_SOURCE_DIR}/server/io/cli_options.cpp
  ${PROJECT_SOURCE_DIR}/server/io/disturbance_json.cpp
  ${PROJECT_SOURCE_DIR}/server/io/json_input.cpp
  ${PROJECT_SOURCE_DIR}/server/io/robot_json.cpp
  ${PROJECT_SOURCE_DIR}/server/io/rules_json.cpp
  ${PROJECT_SOURCE_DIR}/server/io/scenario.cpp
  ${PROJECT_SOURCE_DIR}/server/io/scenario_ghosts.cpp
  ${PROJECT_SOURCE_DIR}/server/io/trajectory_json.cpp
  ${PROJECT_SOURCE_DIR}/server/live/command_json.cpp
  ${PROJECT_SOURCE_DIR}/server/net/http_message.cpp)
target_include_directories(psplab_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(psplab_fuzz PRIVATE PSPLAB_FUZZ_SEED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/seeds")
target_link_libraries(psplab_fuzz PRIVATE psplab_engine nlohmann_json::nlohmann_json)
target_compile_options(psplab_fuzz PRIVATE -fsanitize=fuzzer-no-link
                       -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignore.txt)
target_link_options(psplab_fuzz PRIVATE -fsanitize=fuzzer)

# The CI run: a fixed seed and a fixed number of inputs from the fixed seed corpus, so every run
# explores the same inputs. New inputs go to a scratch corpus folder in the build tree (never into
# the repository); crash reproducers go to build/fuzz/artifacts/.
set(PSPLAB_FUZZ_RUNS 50000 CACHE STRING "Inputs the ctest fuzz run executes")
set(FUZZ_SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz.json_boundary
  COMMAND ${CMAKE_COMMAND} -E env UBSAN_OPTIONS=print_stacktrace=1
          sh -c "rm -rf '${FUZZ_SCRATCH}' && mkdir -p '${FUZZ_SCRATCH}' '${CMAKE_CURRENT_BINARY_DIR}/artifacts' && \
exec '$<TARGET_FILE:psplab_fuzz>' -seed=1 -runs=${PSPLAB_FUZZ_RUNS} -max_len=262144 -timeout=60 -rss_limit_mb=2048 \
-dict='${CMAKE_CURRENT_SOURCE_DIR}/json.dict' -artifact_prefix='${CMAKE_CURRENT_BINARY_DIR}/artifacts/' -print_final_stats=1 \
'${FUZZ_SCRATCH}' '${CMAKE_CURRENT_SOURCE_DIR}/seeds' '${PROJECT_SOURCE_DIR}/assets/scenarios'")
set_tests_properties(fuzz.json_boundary PROPERTIES TIMEOUT 900)
