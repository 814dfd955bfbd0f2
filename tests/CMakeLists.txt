find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(web)     # browser tests of the dashboard (node --test + chromium)
add_subdirectory(docker)  # the Docker runtime stage, staged and run as a non-root user

# One test executable per source tree; one test file per source file inside it.
file(GLOB_RECURSE PSPLAB_ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
add_executable(engine_tests ${PSPLAB_ENGINE_TESTS})
target_link_libraries(engine_tests PRIVATE psplab_engine GTest::gtest_main psplab_warnings)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

file(GLOB_RECURSE PSPLAB_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*.cpp)
# The allocation test replaces the global operator new: its own binary.
set(PSPLAB_ALLOC_TEST ${CMAKE_CURRENT_SOURCE_DIR}/server/live/loop_core_alloc_test.cpp)
list(REMOVE_ITEM PSPLAB_SERVER_TESTS ${PSPLAB_ALLOC_TEST})
add_executable(live_alloc_tests ${PSPLAB_ALLOC_TEST})
target_link_libraries(live_alloc_tests PRIVATE psplab_app GTest::gtest_main psplab_warnings)
# g++ 12 sees the replacement operators' malloc/free pair as a new/free mismatch once inlined.
target_compile_options(live_alloc_tests PRIVATE -Wno-mismatched-new-delete)
gtest_discover_tests(live_alloc_tests DISCOVERY_TIMEOUT 60)
if(PSPLAB_SERVER_TESTS)
add_executable(server_tests ${PSPLAB_SERVER_TESTS})
target_link_libraries(server_tests PRIVATE psplab_app GTest::gtest_main psplab_warnings)
target_compile_definitions(server_tests PRIVATE
  PSPLAB_BINARY="$<TARGET_FILE:psplab>" PSPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(server_tests psplab)
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 60)
endif()
