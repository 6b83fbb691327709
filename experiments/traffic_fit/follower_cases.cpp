#include "mast/experiments/traffic_fit/follower_cases.hpp"

#include <algorithm>
#include <cmath>

namespace mast::experiments::traffic_fit {

using problems::IdentificationCase;

std::vector<problems::FollowerCase> follower_cases(const IdentificationCase& c,
                                                   const std::vector<int>& data_id) {
  const auto K = c.steps();
  std::vector<int> row_of(static_cast<std::size_t>(c.scene.size()), -1);
  for (std::size_t r = 0; r < c.modelled.size(); ++r) row_of[static_cast<std::size_t>(c.modelled[r])] = static_cast<int>(r);
  std::vector<const dynamics::traffic::UnmodelledTrack*> track(static_cast<std::size_t>(c.scene.size()), nullptr);
  for (const auto& tr : c.tracks) track[static_cast<std::size_t>(tr.vehicle)] = &tr;
  auto observed = [&](int id, int k) {  // y, vy of any vehicle at step k
    dynamics::traffic::Vehicle v = c.scene.vehicles[static_cast<std::size_t>(id)];
    const int r = row_of[static_cast<std::size_t>(id)];
    const double t = k * c.step;
    if (r >= 0) {
      const int a = std::max(0, k - 1), b = std::min(K, k + 1);
      v.y = c.observed_y(k, r);
      v.vy = k == 0 ? v.vy : (c.observed_y(b, r) - c.observed_y(a, r)) / ((b - a) * c.step);
    } else if (track[static_cast<std::size_t>(id)] != nullptr) {
      dynamics::traffic::track_state(*track[static_cast<std::size_t>(id)], t, v);
    } else {
      v.y += v.vy * t;
    }
    return v;
  };
  std::vector<problems::FollowerCase> out;
  for (std::size_t r = 0; r < c.modelled.size(); ++r) {
    const int id = c.modelled[r];
    problems::FollowerCase f;
    f.name = c.name + " vehicle " + std::to_string(data_id[static_cast<std::size_t>(id)]);
    f.length = c.scene.vehicles[static_cast<std::size_t>(id)].length;
    f.leader_length = 0;
    for (int k = 0; k <= K; ++k) {
      const auto me = observed(id, k);
      f.t.push_back(k * c.step);
      f.y.push_back(me.y);
      f.vy.push_back(me.vy);
      const auto& ny = c.graphs[static_cast<std::size_t>(std::min(k, K - 1))].y[static_cast<std::size_t>(id)];
      const dynamics::traffic::Influence* lead = nullptr;
      for (const auto& e : ny)
        if (e.from >= 0 && (lead == nullptr || e.weight > lead->weight)) lead = &e;
      if (lead == nullptr) {
        f.leader_y.push_back(std::nan(""));
        f.leader_vy.push_back(std::nan(""));
        continue;
      }
      const auto l = observed(lead->from, k);
      if (f.leader_length == 0) f.leader_length = l.length;
      f.leader_y.push_back(l.y - (l.length - f.leader_length) / 2);
      f.leader_vy.push_back(l.vy);
    }
    if (f.leader_length == 0) f.leader_length = 4.5;
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace mast::experiments::traffic_fit
