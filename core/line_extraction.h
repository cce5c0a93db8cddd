#ifndef DOORNAV_CORE_LINE_EXTRACTION_H_
#define DOORNAV_CORE_LINE_EXTRACTION_H_

#include <vector>

#include "core/laser_scan.h"
#include "core/pose2.h"

namespace doornav {

// A line segment found in a scan, in the laser frame, from the first to the
// last of its points in beam order.
struct ScanSegment {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
  int points = 0;
  int first_beam = 0, last_beam = 0;  // the beams of its first and last points
  double length() const { return (b - a).norm(); }
};

struct LineExtractionOptions {
  // Douglas-Peucker: split where a point lies farther than this from the chord.
  double split_distance_m = 0.03;
  // Consecutive points farther apart than max(gap_m, gap_factor * range *
  // angle_increment) start a new polyline (an occlusion or a doorway).
  double gap_m = 0.15;
  // Adaptive breakpoints (Borges & Aldon 2004): points along a wall seen at
  // an incidence of lambda are r dphi / sin(lambda) apart; 11.5 = 1 / sin(5
  // deg) keeps walls down to 5 deg incidence in one run.
  double gap_factor = 11.5;
  int min_points = 4;
  double min_length_m = 0.15;
};

// Extracts the polygon of a scan (Douglas & Peucker 1973; the paper's Fig. 3)
// and returns its edges as segments, each refitted to its points by total
// least squares with the end points projected onto the fitted line.
// Scratch vectors are members: repeated calls do not allocate once grown.
class LineExtractor {
 public:
  explicit LineExtractor(const LineExtractionOptions& options = {}) : options_(options) {}
  void Extract(const LaserScan& scan, std::vector<ScanSegment>* out);

 private:
  void Split(int first, int last);
  void Emit(int first, int last, std::vector<ScanSegment>* out) const;

  LineExtractionOptions options_;
  std::vector<Vec2> points_;
  std::vector<int> beams_;
  std::vector<int> vertices_;
  std::vector<std::pair<int, int>> stack_;
};

}  // namespace doornav

#endif  // DOORNAV_CORE_LINE_EXTRACTION_H_
