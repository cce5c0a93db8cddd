// ROS map YAML + image: the input is the YAML, a NUL byte, then the image
// bytes (written as map.pgm beside the YAML); without a NUL, the YAML alone.

#include "core/error.h"
#include "core/ros_map.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace doornav;
  const std::string in = fuzz::Bytes(data, size);
  const size_t nul = in.find('\0');
  fuzz::WriteScratch("fuzz.pgm", nul == std::string::npos ? "" : in.substr(nul + 1));
  const std::string yaml = fuzz::WriteScratch("fuzz.yaml", in.substr(0, nul));
  try {
    const RosMap map = LoadRosMap(yaml);
    // A map that loads is whole: every cell can be read.
    volatile float sum = 0;
    const int cells = map.grid.width() * map.grid.height();
    for (int i = 0; i < cells; ++i) sum = sum + map.grid.log_odds(i);
  } catch (const InputError&) {
  }
  return 0;
}
