#pragma once
// Treiber's .FCdata as one follower case, read independently of mast's fcdata reader (the IDM
// tests and benchmarks check the calibration, not the reader): t pos v lane gap ID leadID
// leadCl; pos taken as the follower's front, gap as leader rear minus follower front, lengths
// 4.5 m. Leader speed by central differences of its position.
#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "mast/problems/traffic/idm_calibration.hpp"

namespace mast::testing {

inline problems::FollowerCase read_fcdata_follower(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  problems::FollowerCase c;
  c.name = name;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t, pos, v, lane, gap;
    if (!(s >> t >> pos >> v >> lane >> gap)) continue;
    c.t.push_back(t);
    c.y.push_back(pos - c.length / 2);
    c.vy.push_back(v);
    c.leader_y.push_back(pos + gap + c.leader_length / 2);
  }
  const std::size_t n = c.size();
  c.leader_vy.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    c.leader_vy[i] = std::max(0.0, (c.leader_y[b] - c.leader_y[a]) / (c.t[b] - c.t[a]));
  }
  return c;
}

/// Treiber's NGSIM follower shipped with the traffic_fit experiments (MAST_SOURCE_DIR is defined
/// by the test and benchmark targets).
inline std::string veh24_path() { return std::string(MAST_SOURCE_DIR) + "/experiments/traffic_fit/data/veh24.FCdata"; }

}  // namespace mast::testing
