find_package(benchmark REQUIRED)
file(GLOB PSPLAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(psplab_bench ${PSPLAB_BENCH_SOURCES})
target_link_libraries(psplab_bench PRIVATE psplab_engine psplab_live benchmark::benchmark benchmark::benchmark_main)
