find_package(GTest REQUIRED)
include(GoogleTest)

# Paths the tests read: the repo (for maps/ and tests/data/) and the shared
# public data beside the checkout (tests using it skip when it is absent).
set(DOORNAV_TEST_DEFINES
  DOORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DOORNAV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  DOORNAV_BINARY="$<TARGET_FILE:doornav>")

function(doornav_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${DOORNAV_TEST_DEFINES})
  add_dependencies(${name} doornav)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

doornav_test(core_test
  SOURCES core/pose2_test.cc core/geometry_test.cc core/laser_scan_test.cc
          core/occupancy_grid_test.cc core/door_test.cc core/ros_map_test.cc
          core/scenario_test.cc core/run_log_test.cc core/carmen_log_test.cc
          core/line_extraction_test.cc
  LIBS doornav_core doornav_opencv ZLIB::ZLIB)
doornav_test(cli_test SOURCES app/cli_test.cc app/experiment_test.cc app/fault_test.cc LIBS doornav_core)
doornav_test(sim_test SOURCES sim/laser_sim_test.cc sim/simulator_test.cc
  LIBS doornav_sim doornav_opencv)
doornav_test(localization_test SOURCES localization/particle_filter_test.cc
  localization/door_filter_test.cc localization/bad_input_test.cc LIBS doornav_navigation doornav_sim doornav_localization)
doornav_test(planning_test SOURCES planning/planner_test.cc LIBS doornav_planning)
doornav_test(navigation_test SOURCES navigation/session_test.cc LIBS doornav_navigation)
doornav_test(server_test SOURCES server/server_test.cc LIBS doornav_server)
# VDA 5050 over MQTT against a real mosquitto broker the tests start.
doornav_test(mqtt_test SOURCES server/mqtt_test.cc LIBS doornav_server)

# The browser test (tests/web): Debian chromium driven by npm playwright-core
# against a real `doornav serve`; screenshots land in build/screenshots.
# It waits for the live estimate to follow a moved door within 20 s; run
# beside the mapping tests on 2 cores it missed that twice (ctest -j2), so
# it runs alone.
find_program(NODE node REQUIRED)
add_test(NAME web_viewer COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/tests/web/viewer.test.mjs)
set_tests_properties(web_viewer PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "DOORNAV_BINARY=$<TARGET_FILE:doornav>;DOORNAV_SCREENSHOT_DIR=${CMAKE_BINARY_DIR}/screenshots")
doornav_test(mapping_test SOURCES mapping/door_mapper_test.cc LIBS doornav_mapping doornav_sim)
# Door detection on 12 random worlds the mapper was not tuned on (every
# detectable door, no false door, hinge and length within 5 cm, spurious
# occupied cells at most 1 %; random-12 needs its door's first angle, seen
# as a leaf once, in the swept range that is cut out).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME mapping_random_worlds COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/mapping_worlds.py
  --doornav $<TARGET_FILE:doornav> --seeds 1-12 --max-spurious 0.01 --check)
# (Label "sweep": figures of found doors, not memory checks; the ASan pass,
# scripts/sanitize.sh, leaves them out. COST: the longest tests, started
# first, so the suite does not end on one of them with the other core idle.)
set_tests_properties(mapping_random_worlds PROPERTIES TIMEOUT 600 LABELS sweep COST 1000)
# The same targets on buildings turned 30 deg (walls off the grid's axes),
# with and without pose noise (the spurious fraction is checked without).
add_test(NAME mapping_rotated_worlds COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/mapping_worlds.py
  --doornav $<TARGET_FILE:doornav> --seeds 401-406 --rotate 30 --noise --max-spurious 0.01 --check)
set_tests_properties(mapping_rotated_worlds PROPERTIES TIMEOUT 300 LABELS sweep COST 900)

# The server's contracts checked by the real tools (promtool, swagger-cli).
add_test(NAME server_contracts COMMAND bash ${PROJECT_SOURCE_DIR}/tests/server/contract_test.sh
  $<TARGET_FILE:doornav> ${PROJECT_SOURCE_DIR})
set_tests_properties(server_contracts PROPERTIES TIMEOUT 120)

# Replays of the fuzz corpora (tests/fuzz; scripts/fuzz.sh fuzzes).
add_subdirectory(fuzz)

# Bounded loopback load: wrk (64 connections) on /api/state and /api/map.png
# while 50 SSE clients come and go; fails on any error or memory growth.
add_test(NAME server_load COMMAND bash ${PROJECT_SOURCE_DIR}/bench/load.sh --check --seconds 4
  $<TARGET_FILE:doornav>)
set_tests_properties(server_load PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
