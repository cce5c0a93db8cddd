#ifndef DOORNAV_SERVER_REQUESTS_H_
#define DOORNAV_SERVER_REQUESTS_H_

// The JSON bodies of the POST routes, parsed and checked apart from the
// handlers (so the fuzzers reach them without a socket).

#include <stdexcept>
#include <string>
#include <vector>

#include "core/pose2.h"

namespace doornav::server {

// A body the server will not take: `code` is the error code of the reply
// (bad_json: not JSON; bad_request: wrong shape), the message names the key.
class BodyError : public std::runtime_error {
 public:
  BodyError(std::string code, const std::string& message)
      : std::runtime_error(message), code_(std::move(code)) {}
  const std::string& code() const { return code_; }

 private:
  std::string code_;
};

struct GoalBody {
  Pose2 goal;
  std::vector<Pose2> via;
};

// POST /api/goal: {"goal": [x, y, theta], "via": [[x, y, theta], ...]};
// theta may be left out (0). Throws BodyError.
GoalBody ParseGoalBody(const std::string& body);

// POST /api/doors/{id}: {"angle": radians}. Throws BodyError.
double ParseDoorBody(const std::string& body);

}  // namespace doornav::server

#endif  // DOORNAV_SERVER_REQUESTS_H_
