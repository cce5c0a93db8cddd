add_executable(doornav main.cc check_command.cc sim_commands.cc localize_command.cc plan_command.cc navigate_command.cc serve_command.cc map_command.cc experiment_command.cc)
target_link_libraries(doornav PRIVATE
  doornav_core doornav_sim doornav_mapping doornav_localization doornav_planning
  doornav_navigation doornav_server CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(doornav PRIVATE DOORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
