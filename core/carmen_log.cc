#include "core/carmen_log.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "core/error.h"

namespace doornav {
namespace {

// Splits a line into whitespace-separated tokens (views into `line`).
void Tokenize(const std::string& line, std::vector<std::string>* tokens) {
  tokens->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) tokens->emplace_back(line, start, i - start);
  }
}

class LineParser {
 public:
  LineParser(const std::vector<std::string>& tokens, const std::string& where)
      : tokens_(tokens), where_(where) {}

  double Number() {
    if (next_ >= tokens_.size()) {
      throw InputError(where_ + ": " + tokens_[0] + ": line ends early (field " +
                       std::to_string(next_) + ")");
    }
    const std::string& tok = tokens_[next_];
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') {
      throw InputError(where_ + ": " + tokens_[0] + ": field " + std::to_string(next_) +
                       " is not a number ('" + tok + "')");
    }
    ++next_;
    return v;
  }
  int Count(int max) {
    const double v = Number();
    if (v < 0 || v > max || v != static_cast<int>(v)) {
      throw InputError(where_ + ": " + tokens_[0] + ": bad count " + tokens_[next_ - 1]);
    }
    return static_cast<int>(v);
  }
  void Skip(size_t n) { next_ += n; }
  size_t remaining() const { return tokens_.size() - next_; }

 private:
  const std::vector<std::string>& tokens_;
  const std::string& where_;
  size_t next_ = 1;
};

}  // namespace

CarmenLog ReadCarmenLog(const std::string& path, const CarmenReadOptions& options) {
  const std::unique_ptr<gzFile_s, int (*)(gzFile)> file(gzopen(path.c_str(), "rb"), gzclose);
  if (!file) throw InputError(path + ": cannot open: " + std::strerror(errno));

  CarmenLog log;
  std::string line;
  std::vector<std::string> tokens;
  char buffer[1 << 16];
  int number = 0;
  bool eof = false;
  while (!eof) {
    // A line may be longer than the buffer: gzgets returns it in pieces.
    line.clear();
    while (true) {
      if (!gzgets(file.get(), buffer, sizeof(buffer))) {
        eof = true;
        break;
      }
      line += buffer;
      if (!line.empty() && line.back() == '\n') break;
    }
    if (eof && line.empty()) break;
    ++number;
    Tokenize(line, &tokens);
    if (tokens.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    LineParser p(tokens, where);
    const std::string& type = tokens[0];
    if (type == "FLASER") {
      LogRecord r;
      const int n = p.Count(100000);
      r.scan.ranges_m.resize(n);
      for (int i = 0; i < n; ++i) r.scan.ranges_m[i] = static_cast<float>(p.Number());
      p.Skip(3);  // laser pose x y theta: equal to odom in corrected logs
      const double ox = p.Number(), oy = p.Number(), ot = p.Number();
      r.odom = {ox, oy, NormalizeAngle(ot)};
      r.t_s = p.Number();  // ipc timestamp
      r.scan.angle_min_rad = -options.flaser_fov_rad / 2.0;
      r.scan.angle_increment_rad =
          n <= 1 ? 0.0 : options.flaser_fov_rad / (n % 2 == 0 ? n : n - 1);
      r.scan.range_max_m = options.max_range_m;
      log.records.push_back(std::move(r));
    } else if (type == "ROBOTLASER1") {
      LogRecord r;
      p.Skip(1);  // laser type
      r.scan.angle_min_rad = p.Number();
      p.Skip(1);  // field of view
      r.scan.angle_increment_rad = p.Number();
      r.scan.range_max_m = std::min(p.Number(), options.max_range_m);
      if (!(r.scan.range_max_m > 0.0)) r.scan.range_max_m = options.max_range_m;
      p.Skip(2);  // accuracy, remission mode
      const int n = p.Count(100000);
      r.scan.ranges_m.resize(n);
      for (int i = 0; i < n; ++i) r.scan.ranges_m[i] = static_cast<float>(p.Number());
      const int remissions = p.Count(100000);
      p.Skip(remissions);
      // Function arguments have no evaluation order: read fields one by one.
      Pose2 map_T_laser, map_T_robot;
      map_T_laser.x = p.Number();
      map_T_laser.y = p.Number();
      map_T_laser.theta = p.Number();
      map_T_robot.x = p.Number();
      map_T_robot.y = p.Number();
      map_T_robot.theta = p.Number();
      r.odom = map_T_robot;
      r.robot_T_laser = map_T_robot.Inverse() * map_T_laser;
      p.Skip(5);  // tv rv forward_safety side_safety turn_axis
      r.t_s = p.Number();
      log.records.push_back(std::move(r));
    } else if (type == "ODOM") {
      for (int i = 0; i < 6; ++i) p.Number();  // x y theta tv rv accel: checked only
      ++log.odom_lines;
    } else {
      ++log.skipped_lines;
    }
  }
  return log;
}

}  // namespace doornav
