#ifndef DOORNAV_TESTS_FUZZ_FUZZ_UTIL_H_
#define DOORNAV_TESTS_FUZZ_FUZZ_UTIL_H_

// Shared by the fuzz targets: a scratch folder per process, and files in it.
// The loaders under test read files (as users call them), so each input is
// written to a file first.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace doornav::fuzz {

inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("doornav_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string WriteScratch(const std::string& name, const std::string& bytes) {
  const std::string path = (ScratchDir() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

inline std::string Bytes(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A valid 4 x 4 map (map.yaml + map.pgm) in the scratch folder, for targets
// whose input names a map.
inline std::string ScratchMap() {
  static const std::string yaml = [] {
    std::string pgm = "P5\n4 4\n255\n";
    for (int i = 0; i < 16; ++i) pgm += static_cast<char>(i % 5 == 0 ? 0 : 254);
    WriteScratch("map.pgm", pgm);
    return WriteScratch("map.yaml", "image: map.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n");
  }();
  return yaml;
}

}  // namespace doornav::fuzz

#endif  // DOORNAV_TESTS_FUZZ_FUZZ_UTIL_H_
