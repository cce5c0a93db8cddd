// CARMEN log (plain text; zlib reads gzip'd input too).

#include "core/carmen_log.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace doornav;
  try {
    ReadCarmenLog(fuzz::WriteScratch("fuzz.log", fuzz::Bytes(data, size)));
  } catch (const InputError&) {
  }
  return 0;
}
