# The psplab binary's libraries, one per folder, bottom layer first. Each library links only the
# layers below it, and cmake/check_layers.cmake fails the build when a source includes a header
# of a layer above its own (or a crosscheck header outside report/ and cli/), so the layering is
# what the build enforces, not a convention:
#
#   io → batch → live → classroom → net → cli   (and tools/bench_ws between net and cli)
#   io → store → classroom                      (the SQLite store of psplab serve --data)
#   crosscheck → report → cli           (report also uses io and batch)
#
# Boost.Beast is header-only and compiled only in net/http_server.cpp and net/ws_session.cpp.
# Only crosscheck links MuJoCo; report and cli get it through crosscheck.
find_package(Boost 1.81 REQUIRED)
find_package(Threads REQUIRED)

# One static library psplab_<folder> from server/<folder>/*.cpp (plus extra sources), linking
# the given libraries publicly.
function(psplab_layer folder)
  cmake_parse_arguments(PARSE_ARGV 1 layer "" "" "SOURCES;LINK")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  add_library(psplab_${folder} STATIC ${sources} ${layer_SOURCES})
  target_include_directories(psplab_${folder} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(psplab_${folder} PUBLIC ${layer_LINK} PRIVATE psplab_warnings)
  add_dependencies(psplab_${folder} psplab_check_layers)
endfunction()

# The layer check runs whenever a source of engine/, server/ or tools/ changes.
file(GLOB_RECURSE PSPLAB_LAYERED_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/engine/*.[ch]pp ${PROJECT_SOURCE_DIR}/server/*.[ch]pp ${PROJECT_SOURCE_DIR}/tools/*.[ch]pp)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers.checked
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/layers.checked
  DEPENDS ${PSPLAB_LAYERED_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking that every include points down the layers")
add_custom_target(psplab_check_layers DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers.checked)

# io: the input and output formats (JSON, CSV, scenario files, command-line options).
psplab_layer(io LINK psplab_engine nlohmann_json::nlohmann_json)

# batch: headless runs, sweeps and the interaction generator.
psplab_layer(batch LINK psplab_io Threads::Threads)

# crosscheck: the MuJoCo model and the dynamics cross-check. MuJoCo (Debian's libmujoco-dev) is
# found by hand: the package's CMake config names /usr/include/libqhull_r, which no package of
# Debian 12 installs.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
psplab_layer(crosscheck LINK psplab_engine ${MUJOCO_LIBRARY})
target_include_directories(psplab_crosscheck SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})

# report: `psplab report`'s experiments, figures and Markdown.
psplab_layer(report LINK psplab_batch psplab_crosscheck)
target_compile_definitions(psplab_report PRIVATE PSPLAB_VERSION="${PROJECT_VERSION}")

# live: the live session (real-time thread, commands, ring buffers, events).
psplab_layer(live LINK psplab_batch Threads::Threads)

# store: psplab serve's embedded SQLite store (Debian's libsqlite3-dev).
find_package(SQLite3 REQUIRED)
psplab_layer(store LINK psplab_io SQLite::SQLite3 Threads::Threads)

# classroom: the class's domain (the roster, tokens and rights, forks and branches, the gains lock,
# the challenge, the keeper, the library service); no HTTP, no Beast.
psplab_layer(classroom LINK psplab_live psplab_store)

# net: HTTP + WebSocket. The OpenAPI document (net/openapi.json) is compiled in as a string;
# editing the JSON re-runs CMake.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/net/openapi.json PSPLAB_OPENAPI_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/net/openapi.json)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/net/openapi_document.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)
psplab_layer(net SOURCES ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp LINK psplab_classroom Boost::headers)

# cli: the subcommands. The repository's web/ and assets/demos folders are the defaults of
# `psplab serve` when the binary is not in a build tree.
psplab_layer(cli LINK psplab_net psplab_report psplab_bench_ws)
target_compile_definitions(psplab_cli PRIVATE PSPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(psplab main.cpp)
target_link_libraries(psplab PRIVATE psplab_cli psplab_warnings)
