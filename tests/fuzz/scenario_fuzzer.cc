// Scenario JSON (DESIGN.md "Scenario").

#include "core/error.h"
#include "core/scenario.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace doornav;
  try {
    ParseScenario(fuzz::Bytes(data, size), (fuzz::ScratchDir() / "fuzz.scenario.json").string());
  } catch (const InputError&) {
  }
  return 0;
}
