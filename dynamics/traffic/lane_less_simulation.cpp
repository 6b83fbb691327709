#include "mast/dynamics/traffic/lane_less_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "mast/common/chunk_pool.hpp"
#include "mast/dynamics/traffic/vehicle_chunks.hpp"
#include "mast/dynamics/integrators/rk4.hpp"

namespace mast::dynamics::traffic {

namespace {

[[noreturn]] void bad_option(const char* key, double value, const char* limit) {
  std::ostringstream msg;
  msg << "lane-less simulation: " << key << " = " << value << " " << limit;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void validate_lane_less(const TrafficScene& scene, const std::vector<UnmodelledTrack>& tracks,
                        const LaneLessOptions& o) {
  validate_scene(scene);
  validate_cone_options(o.cones);
  if (!(std::isfinite(o.duration) && o.duration >= 0)) bad_option("duration", o.duration, "s must be >= 0");
  if (!(std::isfinite(o.step) && o.step > 0)) bad_option("step", o.step, "s must be > 0");
  if (o.substeps < 1) bad_option("substeps", o.substeps, "must be >= 1");
  if (!(o.output_interval >= 0)) bad_option("output_interval", o.output_interval, "s must be >= 0");
  if (o.output_interval > 0) {
    const double ratio = o.output_interval / o.step;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * std::max(1.0, ratio) || std::round(ratio) < 1)
      bad_option("output_interval", o.output_interval, "s must be a positive multiple of step");
  }
  if (!(o.min_hold >= 0)) bad_option("min_hold", o.min_hold, "s must be >= 0");
  if (o.threads < 0) bad_option("threads", o.threads, "must be >= 0 (0: one per core)");
  if (!(std::isfinite(o.cone_skin) && o.cone_skin >= 0)) bad_option("cone_skin", o.cone_skin, "m must be >= 0 and finite");
  for (const UnmodelledTrack& tr : tracks) {
    if (tr.vehicle < 0 || tr.vehicle >= scene.size() ||
        scene.vehicles[static_cast<std::size_t>(tr.vehicle)].modelled)
      bad_option("track vehicle", tr.vehicle, "must be the id of an unmodelled vehicle");
    if (tr.t.empty() || tr.t.size() != tr.x.size() || tr.t.size() != tr.y.size())
      bad_option("track samples", static_cast<double>(tr.t.size()), "must be >= 1 with as many x and y");
    for (std::size_t k = 1; k < tr.t.size(); ++k)
      if (!(tr.t[k] > tr.t[k - 1])) bad_option("track t", tr.t[k], "s must increase strictly");
  }
}

double initial_leader_y(const TrafficScene& scene, const LaneLessOptions& o) {
  if (!std::isnan(o.leader_y0)) return o.leader_y0;
  double foremost = -std::numeric_limits<double>::infinity();
  for (const Vehicle& v : scene.vehicles)
    if (v.modelled) foremost = std::max(foremost, v.y);
  if (foremost == -std::numeric_limits<double>::infinity()) foremost = 0;
  return foremost + o.gains.g_y + o.gains.k_tilde * o.gains.v_y0;
}

LaneLessUpdates lane_less_updates(const LaneLessOptions& o) {
  return {std::lround(std::ceil(o.duration / o.step - 1e-9)),
          o.output_interval > 0 ? std::lround(o.output_interval / o.step) : 0};
}

namespace {

struct Environment {
  std::vector<Vehicle> now;                  // every vehicle; unmodelled entries are moved
  std::vector<const UnmodelledTrack*> track;  // by id
  std::vector<Vehicle> start;                // scene at t = 0

  void move_unmodelled(double t) {
    for (std::size_t id = 0; id < now.size(); ++id) {
      if (now[id].modelled) continue;
      if (track[id] != nullptr) {
        track_state(*track[id], t, now[id]);
      } else {
        now[id].x = start[id].x + start[id].vx * t;
        now[id].y = start[id].y + start[id].vy * t;
      }
    }
  }
};

}  // namespace

void track_state(const UnmodelledTrack& tr, double t, Vehicle& v) {
  const auto& T = tr.t;
  if (T.size() == 1) {
    v.x = tr.x[0], v.y = tr.y[0], v.vx = 0, v.vy = 0;
    return;
  }
  std::size_t k = static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
  k = std::clamp<std::size_t>(k, 1, T.size() - 1);
  const double h = T[k] - T[k - 1];
  v.vx = (tr.x[k] - tr.x[k - 1]) / h;
  v.vy = (tr.y[k] - tr.y[k - 1]) / h;
  const double s = t - T[k - 1];  // beyond either end: the end segment's velocity
  v.x = tr.x[k - 1] + v.vx * s;
  v.y = tr.y[k - 1] + v.vy * s;
}

LaneLessTrace simulate_lane_less(const TrafficScene& scene,
                                 const std::vector<UnmodelledTrack>& tracks,
                                 const LaneLessOptions& o) {
  validate_lane_less(scene, tracks, o);
  const LaneLessGains<double>& p = o.gains;
  LaneLessTrace trace;
  trace.modelled = modelled_ids(scene);
  const std::vector<int>& modelled = trace.modelled;
  const auto k = static_cast<Eigen::Index>(modelled.size());
  std::vector<int> row_of(static_cast<std::size_t>(scene.size()), -1);
  for (Eigen::Index r = 0; r < k; ++r) row_of[static_cast<std::size_t>(modelled[static_cast<std::size_t>(r)])] = static_cast<int>(r);

  const double leader_y0 = initial_leader_y(scene, o);
  auto leader_at = [&](double t) { return leader_y0 + p.v_y0 * t; };

  Environment env;
  env.start = scene.vehicles;
  env.now = scene.vehicles;
  env.track.assign(scene.vehicles.size(), nullptr);
  for (const UnmodelledTrack& tr : tracks) env.track[static_cast<std::size_t>(tr.vehicle)] = &tr;
  env.move_unmodelled(0);

  Eigen::VectorXd s(4 * k);
  for (Eigen::Index r = 0; r < k; ++r) {
    const Vehicle& v = scene.vehicles[static_cast<std::size_t>(modelled[static_cast<std::size_t>(r)])];
    s.segment<4>(4 * r) << v.x, v.y, v.vx, v.vy;
  }

  Rk4Stages<Eigen::VectorXd> stages(4 * k);
  TrafficScene current = scene;  // positions at the current update
  auto sync = [&](double t) {
    env.move_unmodelled(t);
    current.vehicles = env.now;
    for (Eigen::Index r = 0; r < k; ++r) {
      Vehicle& v = current.vehicles[static_cast<std::size_t>(modelled[static_cast<std::size_t>(r)])];
      v.x = s(4 * r), v.y = s(4 * r + 1), v.vx = s(4 * r + 2), v.vy = s(4 * r + 3);
    }
  };
  // A pool only when some loop can use it (visibility_cones_cgal.cpp splits the drivers alike).
  std::unique_ptr<common::ChunkPool> pool;
  const int threads = common::resolve_threads(o.threads);
  if (threads > 1 && static_cast<std::size_t>(scene.size()) >= 2 * kMinVehiclesPerChunk)
    pool = std::make_unique<common::ChunkPool>(threads);
  trace.threads = pool ? threads : 1;
  std::vector<int> along_road;  // sort_by_key's workspace for the overlap scan
  SceneContacts contacts;
  auto check_overlaps = [&](double t) {
    footprint_contacts(current, along_road, contacts, pool.get());
    trace.overlaps.add(t, contacts);
  };
  auto sample = [&](double t) {
    trace.samples.push_back({t, leader_at(t), current.vehicles});
  };
  ConeGraphs cones;  // reused at every rebuild
  ConeCandidates candidates;
  candidates.skin = o.cone_skin;
  auto build_into = [&](double t, InfluenceGraphs& out) {
    InfluenceOptions io;
    io.leader_y = leader_at(t);
    io.free_vehicles = o.free_vehicles;
    io.min_distance = o.min_distance;
    try {
      if (o.cone_skin > 0) {
        cone_graphs(current, o.cones, candidates, cones, pool.get());
      } else {
        cone_graphs(current, o.cones, ConeSearch::sorted_y, cones, pool.get());
      }
      influence_graphs(current, cones, o.cones, io, out, pool.get());
    } catch (const std::invalid_argument& e) {
      std::ostringstream msg;
      msg << "at t = " << t << " s: " << e.what();
      throw std::invalid_argument(msg.str());
    }
  };

  const LaneLessUpdates counts = lane_less_updates(o);
  const long updates = counts.updates, every = counts.every;
  sync(0);
  sample(0);
  check_overlaps(0);
  InfluenceGraphs graph, next;
  std::vector<char> changed;  // per modelled vehicle: neighbour set changed at this update
  build_into(0, graph);
  double since_switch = 0;
  trace.interval_start.push_back(0);
  if (o.keep_graphs) trace.graphs.push_back(graph);

  const LaneLessFrame frame{&graph, &modelled, &row_of, &env.now, scene.road.width};

  for (long u = 0; u < updates; ++u) {
    const double t0 = static_cast<double>(u) * o.step;
    const double t1 = std::min(o.duration, static_cast<double>(u + 1) * o.step);
    if (u > 0) {
      sync(t0);
      trace.max_off_road = std::max(trace.max_off_road, off_road(current));
      check_overlaps(t0);
      const double leader = leader_at(t0);
      if (o.fixed_graph) {
        if (o.reweight_every_step) reweight(graph, current, leader, o.min_distance, pool.get());
      } else {
        build_into(t0, next);
        GraphSwitchRecord rec{t0, {}};
        changed.assign(modelled.size(), 0);
        auto compare = [&](std::size_t b, std::size_t e) {
          for (std::size_t r = b; r < e; ++r) changed[r] = !graph.same_neighbours(next, modelled[r]);
        };
        if (pool) pool->for_chunks(modelled.size(), kMinVehiclesPerChunk, compare);
        else compare(0, modelled.size());
        for (std::size_t r = 0; r < modelled.size(); ++r)
          if (changed[r]) rec.changed.push_back(modelled[r]);
        if (rec.changed.empty()) {
          if (o.reweight_every_step) std::swap(graph, next);  // same edges, current distances
        } else if (since_switch + 1e-9 < o.min_hold) {
          ++trace.held_switches;  // hysteresis: keep the current edges
          if (o.reweight_every_step) reweight(graph, current, leader, o.min_distance, pool.get());
        } else {
          std::swap(graph, next);
          since_switch = 0;
          trace.switches.push_back(std::move(rec));
          trace.interval_start.push_back(t0);
          if (o.keep_graphs) trace.graphs.push_back(graph);
        }
      }
    }
    const double h = (t1 - t0) / o.substeps;
    auto f = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& out) {
      env.move_unmodelled(t);
      const double leader = leader_at(t);
      if (pool) {
        pool->for_chunks(static_cast<std::size_t>(k), kMinVehiclesPerChunk, [&](std::size_t b, std::size_t e) {
          lane_less_rhs_rows(frame, p, leader, x, out, static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(e));
        });
      } else {
        lane_less_rhs_into(frame, p, leader, x, out);
      }
    };
    for (int q = 0; q < o.substeps; ++q) rk4_step_into(f, t0 + q * h, s, h, stages);
    since_switch += t1 - t0;
    ++trace.updates;
    trace.vehicle_updates += k;
    if ((every > 0 && (u + 1) % every == 0) || u + 1 == updates) {
      sync(t1);
      sample(t1);
    }
    if (u + 1 == updates) check_overlaps(t1);
  }
  trace.cone_list_rebuilds = candidates.rebuilds;
  return trace;
}

}  // namespace mast::dynamics::traffic
