#pragma once
// Which vehicles of a recording can be identified on their own, and over which part of their
// track (the batch identification of docs/traffic_identification.md): each vehicle gets a
// calibration window of `calibration_s` seconds followed by a validation window of
// `validation_s` seconds, placed at the start, the middle or the end of the span it is
// observed over. A vehicle is skipped, with the reason, when its span is shorter than the two
// windows or when two of its samples inside them are more than `max_gap_s` apart (the windows
// are interpolated linearly: a gap would be filled with a straight line the driver never drove).
#include <string>
#include <vector>

#include "mast/fitting/traffic_data/trajectory_set.hpp"

namespace mast::fitting {

enum class WindowPart { start, middle, end };

/// "start" | "middle" | "end"; throws std::invalid_argument for another name.
WindowPart window_part(const std::string& name);
const char* to_string(WindowPart p);

struct VehicleWindowOptions {
  double calibration_s = 20;  // s, > 0
  double validation_s = 10;   // s, >= 0 (0: no validation window)
  WindowPart part = WindowPart::start;
  double max_gap_s = 0.5;     // s, > 0: largest time between two samples inside the windows
};

struct VehicleWindow {
  int id = 0;                  // data id
  int vehicle_class = 0;
  double span_start = 0, span_end = 0;  // s, first and last sample
  double t0 = 0;               // s, start of the calibration window (data time)
  double validation_t0 = 0;    // s, t0 + calibration_s
  std::string skip;            // empty: eligible; else why the vehicle is skipped
  bool eligible() const { return skip.empty(); }
};

/// One entry per vehicle of `set`, in the set's (ascending id) order. Throws
/// std::invalid_argument naming the option for calibration_s <= 0, validation_s < 0 or
/// max_gap_s <= 0 (or any of them not finite).
std::vector<VehicleWindow> vehicle_windows(const TrajectorySet& set, const VehicleWindowOptions& options);

}  // namespace mast::fitting
