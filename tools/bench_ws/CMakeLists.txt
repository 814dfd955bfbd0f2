# psplab_bench_ws: the load tool behind `psplab bench-ws` (a client of the server's own protocol,
# so it sits on net/ and below; server/cli links it).
file(GLOB PSPLAB_BENCH_WS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(psplab_bench_ws STATIC ${PSPLAB_BENCH_WS_SOURCES})
target_include_directories(psplab_bench_ws PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(psplab_bench_ws PUBLIC psplab_net PRIVATE psplab_warnings)
add_dependencies(psplab_bench_ws psplab_check_layers)
