add_library(doornav_server module.cc)
target_include_directories(doornav_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(doornav_server PUBLIC doornav_core)
