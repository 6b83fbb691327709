#include "mast/fitting/traffic/vehicle_windows.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mast::fitting {

WindowPart window_part(const std::string& name) {
  if (name == "start") return WindowPart::start;
  if (name == "middle") return WindowPart::middle;
  if (name == "end") return WindowPart::end;
  throw std::invalid_argument("window part '" + name + "': expected start, middle or end");
}

const char* to_string(WindowPart p) {
  switch (p) {
    case WindowPart::start: return "start";
    case WindowPart::middle: return "middle";
    case WindowPart::end: return "end";
  }
  return "?";
}

std::vector<VehicleWindow> vehicle_windows(const TrajectorySet& set, const VehicleWindowOptions& o) {
  auto check = [](const char* name, double v, bool zero_ok) {
    if (!std::isfinite(v) || v < 0 || (!zero_ok && v == 0)) {
      std::ostringstream m;
      m << name << " = " << v << ": must be " << (zero_ok ? ">= 0" : "> 0") << " and finite";
      throw std::invalid_argument(m.str());
    }
  };
  check("calibration_s", o.calibration_s, false);
  check("validation_s", o.validation_s, true);
  check("max_gap_s", o.max_gap_s, false);
  const double total = o.calibration_s + o.validation_s;
  std::vector<VehicleWindow> out;
  for (const VehicleTrajectory& v : set.vehicles) {
    VehicleWindow w;
    w.id = v.id;
    w.vehicle_class = v.vehicle_class;
    w.span_start = v.t.front();
    w.span_end = v.t.back();
    const double span = w.span_end - w.span_start;
    std::ostringstream why;
    if (span + 1e-9 < total) {
      why << "too short: observed for " << span << " s, the windows need " << total << " s (calibration_s "
          << o.calibration_s << " + validation_s " << o.validation_s << ")";
      w.skip = why.str();
      out.push_back(w);
      continue;
    }
    const double slack = span - total;
    w.t0 = w.span_start + (o.part == WindowPart::start ? 0 : o.part == WindowPart::middle ? slack / 2 : slack);
    w.validation_t0 = w.t0 + o.calibration_s;
    const double t_end = w.t0 + total;
    // The largest step between samples that bound a piece of [t0, t_end].
    for (std::size_t k = 1; k < v.t.size(); ++k) {
      if (v.t[k] <= w.t0 || v.t[k - 1] >= t_end) continue;
      const double gap = v.t[k] - v.t[k - 1];
      if (gap > o.max_gap_s) {
        why << "gap in time: no sample between " << v.t[k - 1] << " s and " << v.t[k] << " s (" << gap
            << " s > max_gap_s " << o.max_gap_s << ")";
        w.skip = why.str();
        break;
      }
    }
    out.push_back(w);
  }
  return out;
}

}  // namespace mast::fitting
