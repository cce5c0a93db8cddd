// VDA 5050 messages from the broker: the first byte picks `order` or
// `instantActions`, the rest is the payload. The vehicle must refuse what it
// cannot take (an error in its state), never throw, and its state must stay
// valid JSON with the required keys.

#include <cstdlib>

#include "server/vda5050.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace doornav;
  if (size == 0) return 0;
  static server::Vda5050Vehicle vehicle(server::FleetIdentity{"doornav", "sim-001", "corridor"});
  navigation::SessionSnapshot s;
  s.estimate.pose = Pose2(1.0, 1.0, 0.0);
  const std::string payload = fuzz::Bytes(data + 1, size - 1);
  const server::VehicleCommand c =
      data[0] & 1 ? vehicle.OnOrder(payload, s) : vehicle.OnInstantActions(payload, s);
  if (c.goal) {
    s.goal = c.goal;
    vehicle.OnPlanned();
  }
  vehicle.Track(s);
  const nlohmann::json state = vehicle.State(s, 1);
  if (!state.contains("nodeStates") || !state["nodeStates"].is_array()) std::abort();
  state.dump();  // throws on invalid UTF-8 from the payload, which would be a bug
  return 0;
}
