# Fuzz targets for every input doornav reads from outside. With
# -DDOORNAV_FUZZ=ON (clang; scripts/fuzz.sh) each becomes a libFuzzer binary
# NAME_fuzzer; otherwise NAME_replay runs the seed corpus and the kept crash
# inputs in corpus/NAME once, as the ctest test fuzz_replay_NAME.
set(doornav_fuzz_core ros_map scenario door_map run_log carmen_log)
set(doornav_fuzz_server http_body vda5050)

foreach(name IN LISTS doornav_fuzz_core doornav_fuzz_server)
  if(name IN_LIST doornav_fuzz_core)
    set(lib doornav_core)
  else()
    set(lib doornav_server)
  endif()
  if(DOORNAV_FUZZ)
    add_executable(${name}_fuzzer ${name}_fuzzer.cc)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    set(target ${name}_fuzzer)
  else()
    add_executable(${name}_replay ${name}_fuzzer.cc replay_main.cc)
    set(target ${name}_replay)
    add_test(NAME fuzz_replay_${name} COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 120)
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${lib})
endforeach()
