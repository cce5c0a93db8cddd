add_library(doornav_core
  carmen_log.cc
  door.cc
  door_map_io.cc
  file_util.cc
  geometry.cc
  json_io.cc
  laser_scan.cc
  line_extraction.cc
  occupancy_grid.cc
  odometry_model.cc
  pgm.cc
  ros_map.cc
  run_log.cc
  scenario.cc
)
target_include_directories(doornav_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(doornav_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp doornav_opencv ZLIB::ZLIB spdlog::spdlog)
