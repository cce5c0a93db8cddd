find_package(benchmark REQUIRED)

function(doornav_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE DOORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

doornav_benchmark(sim_benchmark SOURCES sim_benchmark.cc LIBS doornav_sim)
doornav_benchmark(localization_benchmark SOURCES localization_benchmark.cc
  LIBS doornav_localization doornav_sim)
doornav_benchmark(planning_benchmark SOURCES planning_benchmark.cc LIBS doornav_planning)
doornav_benchmark(mapping_benchmark SOURCES mapping_benchmark.cc LIBS doornav_mapping doornav_sim)

# The ratio script the README quotes runs against the real benchmark (one
# run; it fails when the MCL / door filter pair is missing or a run fails).
if(DOORNAV_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME filter_ratio_script COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/filter_ratio.py
    --benchmark $<TARGET_FILE:localization_benchmark> --runs 1)
  set_tests_properties(filter_ratio_script PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()
