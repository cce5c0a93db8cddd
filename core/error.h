#ifndef DOORNAV_CORE_ERROR_H_
#define DOORNAV_CORE_ERROR_H_

#include <stdexcept>
#include <string>

namespace doornav {

// Bad input at the edges of the system (files, JSON, command-line values).
// The message is one line that names the file, the key or the value, so the
// command line can print it as is and exit with code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace doornav

#endif  // DOORNAV_CORE_ERROR_H_
