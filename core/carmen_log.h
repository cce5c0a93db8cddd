#ifndef DOORNAV_CORE_CARMEN_LOG_H_
#define DOORNAV_CORE_CARMEN_LOG_H_

#include <string>
#include <vector>

#include "core/run_log.h"

namespace doornav {

struct CarmenReadOptions {
  // FLASER lines do not store their limits. Readings at or beyond this count as
  // max range (no return): SICK LMS logs saturate at 81.83/81.91 m, and ACES
  // uses 50 m as its "no return" value.
  double max_range_m = 50.0;
  // FLASER field of view, centred ahead: 180 deg SICK LMS scans.
  double flaser_fov_rad = M_PI;
};

struct CarmenLog {
  std::vector<LogRecord> records;  // one per FLASER / ROBOTLASER1 line
  int odom_lines = 0;
  int skipped_lines = 0;  // unknown messages (PARAM, NEFF, SYNC, comments, ...)
};

// Reads a CARMEN log, plain or gzip'd (zlib reads both). FLASER lines give
// `odom` from their odom_x/y/theta and a scan of fov flaser_fov_rad starting at
// -fov/2, with steps of fov/n for 180/360 beams and fov/(n-1) for 181/361;
// ROBOTLASER1 lines carry their own angles, range limit and laser offset.
// A line of a known message that cannot be parsed is an InputError naming the
// file and the line number.
CarmenLog ReadCarmenLog(const std::string& path, const CarmenReadOptions& options = {});

}  // namespace doornav

#endif  // DOORNAV_CORE_CARMEN_LOG_H_
