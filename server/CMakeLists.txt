add_library(doornav_server http_server.cc mqtt_bridge.cc openapi.cc requests.cc session_runner.cc vda5050.cc views.cc)
target_include_directories(doornav_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(doornav_server PUBLIC doornav_navigation nlohmann_json::nlohmann_json
  Threads::Threads PRIVATE doornav_sim doornav_opencv spdlog::spdlog)
# Debian's cpp-httplib is compiled (libcpp-httplib.so, header declarations
# only); its pkg-config flags carry the feature macros it was built with,
# which change class layouts, so they must be used as given.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(doornav_server PUBLIC PkgConfig::HTTPLIB)
# MQTT for the VDA 5050 fleet interface: Debian's libmosquitto (C API).
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
target_link_libraries(doornav_server PUBLIC PkgConfig::MOSQUITTO)
