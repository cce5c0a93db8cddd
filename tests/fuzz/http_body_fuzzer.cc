// The JSON bodies of POST /api/goal and POST /api/doors/{id}: the first byte
// picks the route, the rest is the body.

#include <cmath>
#include <cstdlib>

#include "server/requests.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace doornav;
  if (size == 0) return 0;
  const std::string body = fuzz::Bytes(data + 1, size - 1);
  try {
    if (data[0] & 1) {
      const server::GoalBody g = server::ParseGoalBody(body);
      // Whatever is accepted is finite.
      if (!std::isfinite(g.goal.x) || !std::isfinite(g.goal.y) || !std::isfinite(g.goal.theta)) std::abort();
      for (const Pose2& p : g.via) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) std::abort();
      }
    } else if (!std::isfinite(server::ParseDoorBody(body))) {
      std::abort();
    }
  } catch (const server::BodyError&) {
  }
  return 0;
}
