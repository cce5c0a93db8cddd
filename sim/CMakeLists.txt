add_library(doornav_sim module.cc)
target_include_directories(doornav_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(doornav_sim PUBLIC doornav_core)
