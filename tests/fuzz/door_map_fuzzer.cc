// Door map JSON (`*.doors.json`); a "map" it names other than map.yaml is
// simply not found.

#include "core/door_map_io.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace doornav;
  fuzz::ScratchMap();
  try {
    LoadDoorMap(fuzz::WriteScratch("fuzz.doors.json", fuzz::Bytes(data, size)));
  } catch (const InputError&) {
  }
  return 0;
}
