add_library(doornav_localization door_filter.cc likelihood_field.cc parallel.cc
  particle_filter.cc)
target_include_directories(doornav_localization PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(doornav_localization PUBLIC doornav_core Threads::Threads PRIVATE doornav_opencv)
target_compile_options(doornav_localization PRIVATE -fno-math-errno -fno-trapping-math)
