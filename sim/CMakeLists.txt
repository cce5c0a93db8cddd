add_library(doornav_sim laser_sim.cc render.cc robot.cc simulator.cc world.cc)
target_include_directories(doornav_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(doornav_sim PUBLIC doornav_core PRIVATE doornav_opencv)
