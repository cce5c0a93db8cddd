add_library(doornav_planning module.cc)
target_include_directories(doornav_planning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(doornav_planning PUBLIC doornav_core)
