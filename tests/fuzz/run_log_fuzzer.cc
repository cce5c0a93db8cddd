// Run log JSONL (DESIGN.md "Run log").

#include <cmath>

#include "core/error.h"
#include "core/run_log.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace doornav;
  try {
    for (const LogRecord& r : ReadRunLog(fuzz::WriteScratch("fuzz.jsonl", fuzz::Bytes(data, size)))) {
      // What was read writes back and reads again.
      LogRecordFromJsonLine(LogRecordToJsonLine(r), "round trip");
    }
  } catch (const InputError&) {
  }
  return 0;
}
