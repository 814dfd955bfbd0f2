find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per source tree; one test file per source file inside it.
file(GLOB_RECURSE PSPLAB_ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
add_executable(engine_tests ${PSPLAB_ENGINE_TESTS})
target_link_libraries(engine_tests PRIVATE psplab_engine GTest::gtest_main psplab_warnings)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

file(GLOB_RECURSE PSPLAB_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*.cpp)
if(PSPLAB_SERVER_TESTS)
add_executable(server_tests ${PSPLAB_SERVER_TESTS})
target_link_libraries(server_tests PRIVATE psplab_app GTest::gtest_main psplab_warnings)
target_compile_definitions(server_tests PRIVATE
  PSPLAB_BINARY="$<TARGET_FILE:psplab>" PSPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(server_tests psplab)
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 60)
endif()

# deploy/: the Kubernetes manifests (parsed with python3-yaml).
file(GLOB PSPLAB_DEPLOY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deploy/*.cpp)
add_executable(deploy_tests ${PSPLAB_DEPLOY_TESTS})
target_link_libraries(deploy_tests PRIVATE psplab_app GTest::gtest_main psplab_warnings)
target_compile_definitions(deploy_tests PRIVATE PSPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(deploy_tests DISCOVERY_TIMEOUT 60)
