add_library(doornav_mapping door_mapper.cc evaluation.cc)
target_include_directories(doornav_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(doornav_mapping PUBLIC doornav_core PRIVATE doornav_opencv)
