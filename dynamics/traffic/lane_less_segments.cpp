#include "mast/dynamics/traffic/lane_less_segments.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

#include "mast/common/chunk_pool.hpp"
#include "mast/dynamics/traffic/vehicle_chunks.hpp"
#include "mast/dynamics/integrators/rk4.hpp"

namespace mast::dynamics::traffic {

namespace {

constexpr int kListEnd = INT_MIN;  // separates the Y, left and right lists of a neighbour set
constexpr long kMaxLayerRounds = 64;  // plus twice the ranks: see the layer iteration

[[noreturn]] void unsupported(const std::string& what) {
  throw std::invalid_argument("lane-less segments: " + what);
}

void validate_segments(const TrafficScene& scene, const LaneLessOptions& o, int ranks) {
  validate_lane_less(scene, {}, o);
  for (int i = 0; i < scene.size(); ++i)
    if (!scene.vehicles[static_cast<std::size_t>(i)].modelled)
      unsupported("vehicle " + std::to_string(i) + " is unmodelled; every vehicle must be modelled");
  if (!std::isfinite(o.cones.range_y))
    unsupported("cones range_y must be finite (it sets the halo's width)");
  if (o.free_vehicles != FreeVehicles::preferred_speed)
    unsupported("free_vehicles must be preferred_speed (reachability from a_0^y is not carried across the cuts)");
  if (o.fixed_graph) unsupported("fixed_graph is not supported");
  if (o.min_hold > 0) unsupported("min_hold must be 0");
  if (!o.reweight_every_step) unsupported("reweight_every_step must be true");
  if (o.keep_graphs) unsupported("keep_graphs is not supported");
  if (o.cone_skin > 0) unsupported("cone_skin must be 0 (the Verlet lists are kept per local vehicle)");
  if (ranks < 1 || scene.size() < ranks)
    unsupported("there are " + std::to_string(scene.size()) + " vehicles for " + std::to_string(ranks) +
                " ranks; every segment needs at least one");
}

/// The link with its traffic and time counted.
class CountedLink {
 public:
  CountedLink(SegmentLink& link, SegmentTraffic& traffic) : link_(link), t_(traffic) {}
  void exchange(const std::vector<double>& to_back, const std::vector<double>& to_front,
                std::vector<double>& from_back, std::vector<double>& from_front) {
    const auto start = std::chrono::steady_clock::now();
    link_.exchange(to_back, to_front, from_back, from_front);
    if (link_.rank() > 0) t_.values_sent += static_cast<long>(to_back.size());
    if (link_.rank() + 1 < link_.ranks()) t_.values_sent += static_cast<long>(to_front.size());
    ++t_.messages;
    t_.link_seconds += seconds_since(start);
  }
  void max_all(std::vector<double>& v) {
    const auto start = std::chrono::steady_clock::now();
    link_.max_all(v);
    t_.link_seconds += seconds_since(start);
  }
  std::vector<std::vector<double>> gather(const std::vector<double>& mine) {
    const auto start = std::chrono::steady_clock::now();
    auto all = link_.gather(mine);
    t_.link_seconds += seconds_since(start);
    return all;
  }

 private:
  static double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  SegmentLink& link_;
  SegmentTraffic& t_;
};

/// A halo or migration record: id, x, y, vx, vy.
struct Record {
  int id = 0;
  std::array<double, 4> x{};
};

/// The records in a buffer of five doubles each (ids are stored exactly as doubles).
std::vector<Record> read_records(const std::vector<double>& buffer) {
  std::vector<Record> out(buffer.size() / 5);
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].id = static_cast<int>(buffer[5 * k]);
    std::copy_n(buffer.begin() + static_cast<std::ptrdiff_t>(5 * k) + 1, 4, out[k].x.begin());
  }
  return out;
}

}  // namespace

LaneLessSegmentsResult simulate_lane_less_segments(const TrafficScene& scene, const LaneLessOptions& o,
                                                   SegmentLink& segment_link) {
  const auto wall_start = std::chrono::steady_clock::now();
  const int ranks = segment_link.ranks(), me = segment_link.rank();
  validate_segments(scene, o, ranks);
  LaneLessSegmentsResult result;
  SegmentTraffic& traffic = result.traffic;
  traffic.rank = me;
  CountedLink link(segment_link, traffic);
  LaneLessTrace& trace = result.trace;
  const int n = scene.size();
  const LaneLessGains<double>& p = o.gains;

  // The halo and the cuts, from the whole road at t = 0 (the same on every rank).
  double max_length = 0, max_width = 0;
  for (const Vehicle& v : scene.vehicles) max_length = std::max(max_length, v.length), max_width = std::max(max_width, v.width);
  const double side_depth = std::min(o.cones.range_x, scene.road.width + max_width + 1.0);
  // The cones' reach, and at least a vehicle length so that every overlapping pair with an
  // owned vehicle is in the local scene (centres up to 1.5 lengths apart).
  const double halo = std::max({o.cones.range_y, std::tan(o.cones.aov_x / 2) * side_depth, max_length}) + max_length + 1.0;
  std::vector<double> fronts;
  for (const Vehicle& v : scene.vehicles) fronts.push_back(v.front());
  std::sort(fronts.begin(), fronts.end());
  std::vector<double> cut(static_cast<std::size_t>(ranks) + 1);
  cut.front() = -std::numeric_limits<double>::infinity();
  cut.back() = std::numeric_limits<double>::infinity();
  for (int r = 1; r < ranks; ++r) {
    const auto k = static_cast<std::size_t>(r) * static_cast<std::size_t>(n) / static_cast<std::size_t>(ranks);
    cut[static_cast<std::size_t>(r)] = (fronts[k - 1] + fronts[k]) / 2;
  }
  // Tied fronts at a cut all go to the segment ahead (ownership is lo <= front < hi), which can
  // leave a segment with none: the same error on every rank, from the shared scene.
  for (int r = 0; r < ranks; ++r) {
    const auto lo = std::lower_bound(fronts.begin(), fronts.end(), cut[static_cast<std::size_t>(r)]);
    const auto hi = std::lower_bound(fronts.begin(), fronts.end(), cut[static_cast<std::size_t>(r) + 1]);
    if (lo == hi) {
      std::ostringstream msg;
      msg << "segment " << r << " of " << ranks << " owns no vehicle at t = 0: the fronts tie at y = "
          << cut[static_cast<std::size_t>(r) + 1] << " m; use fewer ranks";
      unsupported(msg.str());
    }
  }
  for (int r = 1; r + 1 < ranks; ++r) {
    const double length = cut[static_cast<std::size_t>(r) + 1] - cut[static_cast<std::size_t>(r)];
    if (!(length >= halo + max_length)) {
      std::ostringstream msg;
      msg << "segment " << r << " of " << ranks << " is " << length << " m long at t = 0, below the halo "
          << halo << " m + the longest vehicle " << max_length << " m: use fewer ranks or a longer road";
      unsupported(msg.str());
    }
  }
  // The cuts move at the preferred speed v_y0 (the pseudo-leader's), so traffic moving as a
  // whole keeps its ranks and the segments stay balanced; they stay fixed when v_y0 <= 0.
  const double cut_speed = std::max(p.v_y0, 0.0);
  const double lo0 = cut[static_cast<std::size_t>(me)], hi0 = cut[static_cast<std::size_t>(me) + 1];
  double lo = lo0, hi = hi0;  // at the current update
  traffic.cut_back = lo0, traffic.cut_front = hi0, traffic.halo = halo, traffic.cut_speed = cut_speed;

  const double leader_y0 = initial_leader_y(scene, o);  // every vehicle is modelled
  auto leader_at = [&](double t) { return leader_y0 + p.v_y0 * t; };

  // Owned vehicles, ascending ids: state (x, y, vx, vy) and the neighbour sets of the last
  // update (global ids, the three lists separated by kListEnd).
  std::vector<int> owned;
  std::vector<double> state;
  std::vector<std::vector<int>> last_sets;
  for (int i = 0; i < n; ++i) {
    const Vehicle& v = scene.vehicles[static_cast<std::size_t>(i)];
    if (v.front() < lo || v.front() >= hi) continue;
    owned.push_back(i);
    state.insert(state.end(), {v.x, v.y, v.vx, v.vy});
    last_sets.emplace_back();
  }
  traffic.owned_start = static_cast<long>(owned.size());
  // The last layers known of every vehicle: the start of the next layer iteration.
  std::vector<std::array<int, 3>> known_layers(static_cast<std::size_t>(n), {1, 1, 1});

  std::unique_ptr<common::ChunkPool> pool;
  const int threads = common::resolve_threads(o.threads);
  if (threads > 1 && static_cast<std::size_t>(n / ranks) >= 2 * kMinVehiclesPerChunk)
    pool = std::make_unique<common::ChunkPool>(threads);
  trace.threads = pool ? threads : 1;

  // The local scene of the current update: owned and ghost vehicles by global id.
  TrafficScene local;
  local.road = scene.road;
  local.class_names = scene.class_names;
  std::vector<int> gid;             // per local vehicle
  std::vector<int> row_of, rows;    // local vehicle -> row of s, and back (the frame's `modelled`)
  std::vector<int> local_of_owned;  // owned index -> local vehicle
  std::vector<int> send_back, send_front;  // owned indices sent as ghosts, in the order sent
  std::vector<int> ghost_local;     // per ghost (back ones first): its local vehicle
  std::size_t ghosts_back = 0;
  Eigen::VectorXd s;                // owned rows, then the ghosts' rows (from behind, then ahead)
  std::string error;                // this rank's, raised on every rank at the next reduction
  std::vector<double> to_back, to_front, from_back, from_front;

  auto fail = [&](double t, const std::string& what) {
    if (!error.empty()) return;
    std::ostringstream msg;
    msg << "at t = " << t << " s: " << what;
    error = msg.str();
  };
  auto raise_if_any = [&](double t, double flag_failed) {
    if (flag_failed > 0) {
      if (!error.empty()) throw std::invalid_argument(error);
      std::ostringstream msg;
      msg << "at t = " << t << " s: lane-less segments: another rank failed (its error is on its own output)";
      throw std::invalid_argument(msg.str());
    }
  };

  // Steps 1 and 2: migration (from the second update on) and the halo; then the local scene.
  struct Arrival {
    int id = 0;
    std::array<double, 4> x{};
    std::vector<int> sets;
  };
  std::vector<Arrival> arrivals;
  auto prepare = [&](double t, bool migrate) {
    lo = lo0 + cut_speed * t, hi = hi0 + cut_speed * t;  // infinite ends stay infinite
    if (migrate) {
      // Leavers are packed and the others compacted in place (no per-update allocation: a
      // segment holds up to a million vehicles).
      to_back.clear(), to_front.clear();
      std::size_t kept = 0;
      for (std::size_t k = 0; k < owned.size(); ++k) {
        const double front = state[4 * k + 1] + scene.vehicles[static_cast<std::size_t>(owned[k])].length / 2;
        std::vector<double>* out = front < lo ? &to_back : front >= hi ? &to_front : nullptr;
        if (out == nullptr) {
          if (kept != k) {
            owned[kept] = owned[k];
            std::copy_n(&state[4 * k], 4, &state[4 * kept]);
            last_sets[kept] = std::move(last_sets[k]);
          }
          ++kept;
          continue;
        }
        out->push_back(owned[k]);
        out->insert(out->end(), &state[4 * k], &state[4 * k] + 4);
        out->push_back(static_cast<double>(last_sets[k].size()));
        out->insert(out->end(), last_sets[k].begin(), last_sets[k].end());
      }
      link.exchange(to_back, to_front, from_back, from_front);
      arrivals.clear();
      for (const auto* buffer : {&from_back, &from_front}) {
        for (std::size_t q = 0; q < buffer->size();) {
          Arrival a;
          a.id = static_cast<int>((*buffer)[q]);
          std::copy_n(buffer->begin() + static_cast<std::ptrdiff_t>(q) + 1, 4, a.x.begin());
          const auto m = static_cast<std::size_t>((*buffer)[q + 5]);
          for (std::size_t j = 0; j < m; ++j) a.sets.push_back(static_cast<int>((*buffer)[q + 6 + j]));
          q += 6 + m;
          const double front = a.x[1] + scene.vehicles[static_cast<std::size_t>(a.id)].length / 2;
          if (front < lo || front >= hi) {
            std::ostringstream msg;
            msg << "lane-less segments: vehicle " << a.id << " (front at y = " << front
                << " m) crossed a whole segment in one update: segment " << me << " is [" << lo << ", " << hi
                << ") m; use fewer ranks or a shorter step";
            fail(t, msg.str());
          }
          arrivals.push_back(std::move(a));
        }
      }
      traffic.migrated_in += static_cast<long>(arrivals.size());
      std::sort(arrivals.begin(), arrivals.end(), [](const Arrival& a, const Arrival& b) { return a.id < b.id; });
      // Merge the arrivals into the kept vehicles, from the back, in place.
      const std::size_t total = kept + arrivals.size();
      owned.resize(total), state.resize(4 * total), last_sets.resize(total);
      std::size_t w = total, i = kept, j = arrivals.size();
      while (j > 0) {
        --w;
        if (i > 0 && owned[i - 1] > arrivals[j - 1].id) {
          --i;
          owned[w] = owned[i];
          std::copy_n(&state[4 * i], 4, &state[4 * w]);
          last_sets[w] = std::move(last_sets[i]);
        } else {
          --j;
          owned[w] = arrivals[j].id;
          std::copy_n(arrivals[j].x.begin(), 4, &state[4 * w]);
          last_sets[w] = std::move(arrivals[j].sets);
        }
      }
    }

    send_back.clear(), send_front.clear(), to_back.clear(), to_front.clear();
    for (std::size_t k = 0; k < owned.size(); ++k) {
      const double y = state[4 * k + 1];
      auto pack = [&](std::vector<double>& out) {
        out.push_back(owned[k]);
        out.insert(out.end(), &state[4 * k], &state[4 * k] + 4);
      };
      if (me > 0 && y < lo + halo) send_back.push_back(static_cast<int>(k)), pack(to_back);
      if (me + 1 < ranks && y >= hi - halo) send_front.push_back(static_cast<int>(k)), pack(to_front);
    }
    link.exchange(to_back, to_front, from_back, from_front);
    const std::vector<Record> behind = read_records(from_back), ahead = read_records(from_front);
    ghosts_back = behind.size();
    traffic.ghosts += static_cast<long>(behind.size() + ahead.size());
    ++traffic.halo_exchanges;

    // Merge the three id-sorted lists (owned, ghosts behind, ghosts ahead) into the local scene.
    const std::size_t k_owned = owned.size(), total = k_owned + behind.size() + ahead.size();
    local.vehicles.resize(total);
    gid.resize(total), row_of.resize(total), rows.resize(total);
    local_of_owned.resize(k_owned), ghost_local.resize(behind.size() + ahead.size());
    s.resize(static_cast<Eigen::Index>(4 * total));
    std::size_t a = 0, b = 0, c = 0;
    for (std::size_t l = 0; l < total; ++l) {
      const int ia = a < k_owned ? owned[a] : INT_MAX;
      const int ib = b < behind.size() ? behind[b].id : INT_MAX;
      const int ic = c < ahead.size() ? ahead[c].id : INT_MAX;
      std::size_t row;
      const double* x;
      if (ia < ib && ia < ic) {
        row = a, x = &state[4 * a], local_of_owned[a] = static_cast<int>(l), ++a;
      } else {
        const Record& r = ib < ic ? behind[b] : ahead[c];
        const std::size_t ghost = ib < ic ? b++ : behind.size() + c++;
        row = k_owned + ghost, ghost_local[ghost] = static_cast<int>(l);
        x = r.x.data();
      }
      const int id = std::min({ia, ib, ic});
      gid[l] = id;
      row_of[l] = static_cast<int>(row);
      rows[row] = static_cast<int>(l);
      Vehicle& v = local.vehicles[l];
      v = scene.vehicles[static_cast<std::size_t>(id)];
      v.x = x[0], v.y = x[1], v.vx = x[2], v.vy = x[3];
      s.segment<4>(static_cast<Eigen::Index>(4 * row)) << x[0], x[1], x[2], x[3];
    }
    const OffRoad beyond = farthest_off_road(local);
    if (beyond.reach > max_width) {
      std::ostringstream msg;
      msg << "lane-less segments: vehicle " << gid[static_cast<std::size_t>(beyond.vehicle)] << "'s footprint reaches "
          << beyond.reach << " m beyond a road edge, more than the widest vehicle (" << max_width
          << " m): the halo no longer covers its side cones";
      fail(t, msg.str());
    }
    return beyond.reach;
  };

  // Overlaps at t: each rank summarises the pairs whose smaller id it owns (their number and
  // the deepest) and its scene's closest pair; rank 0 merges the summaries into the one-rank
  // record (a constant-size message per rank, however many pairs overlap).
  std::vector<int> along_road;
  SceneContacts contacts;
  auto check_overlaps = [&](double t) {
    footprint_contacts(local, along_road, contacts, pool.get());
    if (ranks == 1) {  // the local scene is the whole road, local ids the global ones
      trace.overlaps.add(t, contacts);
      return;
    }
    long count = 0;
    FootprintOverlap deepest;  // in global ids
    for (const FootprintOverlap& q : contacts.overlaps) {
      if (static_cast<std::size_t>(row_of[static_cast<std::size_t>(q.a)]) >= owned.size()) continue;
      ++count;
      const FootprintOverlap g{gid[static_cast<std::size_t>(q.a)], gid[static_cast<std::size_t>(q.b)], q.depth};
      if (deeper_than(g, deepest)) deepest = g;
    }
    auto global = [&](int local_id) { return local_id < 0 ? -1.0 : static_cast<double>(gid[static_cast<std::size_t>(local_id)]); };
    const auto all = link.gather({static_cast<double>(count), static_cast<double>(deepest.a), static_cast<double>(deepest.b),
                                  deepest.depth, contacts.min_separation, global(contacts.closest_a), global(contacts.closest_b)});
    if (me != 0) return;
    long total = 0;
    FootprintOverlap deepest_all;
    double separation = std::numeric_limits<double>::infinity();
    int closest_a = -1, closest_b = -1;
    for (const auto& part : all) {
      total += static_cast<long>(part[0]);
      const FootprintOverlap d{static_cast<int>(part[1]), static_cast<int>(part[2]), part[3]};
      if (part[0] > 0 && deeper_than(d, deepest_all)) deepest_all = d;
      const int pa = static_cast<int>(part[5]), pb = static_cast<int>(part[6]);
      if (part[4] < separation || (part[4] == separation && std::tie(pa, pb) < std::tie(closest_a, closest_b)))
        separation = part[4], closest_a = pa, closest_b = pb;
    }
    trace.overlaps.add(t, total, deepest_all, separation, closest_a, closest_b);
  };

  // Every vehicle's state at t, gathered on rank 0.
  auto sample = [&](double t) {
    std::vector<double> states;
    for (std::size_t k = 0; k < owned.size(); ++k) {
      states.push_back(owned[k]);
      states.insert(states.end(), &state[4 * k], &state[4 * k] + 4);
    }
    const auto all = link.gather(states);
    if (me != 0) return;
    TrafficSample out{t, leader_at(t), scene.vehicles};
    for (const auto& part : all)
      for (const Record& r : read_records(part)) {
        Vehicle& v = out.vehicles[static_cast<std::size_t>(r.id)];
        v.x = r.x[0], v.y = r.x[1], v.vx = r.x[2], v.vy = r.x[3];
      }
    trace.samples.push_back(std::move(out));
  };

  // Step 3: cones, then the layers iterated across the cuts.
  ConeGraphs cones;
  InfluenceGraphs graph;
  GivenLayers given;
  auto build = [&](double t) {
    ConeOptions cone_options = o.cones;
    std::vector<double> reduce{-std::numeric_limits<double>::infinity()};
    for (std::size_t k = 0; k < owned.size(); ++k)
      reduce[0] = std::max(reduce[0], state[4 * k + 1] + scene.vehicles[static_cast<std::size_t>(owned[k])].length / 2);
    link.max_all(reduce);
    cone_options.cut_front = reduce[0];
    const std::size_t total = local.vehicles.size();
    given.y.assign(total, -1), given.left.assign(total, -1), given.right.assign(total, -1);
    for (int l : ghost_local) {
      const auto& known = known_layers[static_cast<std::size_t>(gid[static_cast<std::size_t>(l)])];
      given.y[static_cast<std::size_t>(l)] = known[0];
      given.left[static_cast<std::size_t>(l)] = known[1];
      given.right[static_cast<std::size_t>(l)] = known[2];
    }
    InfluenceOptions io;
    io.leader_y = leader_at(t);
    io.free_vehicles = o.free_vehicles;
    io.min_distance = o.min_distance;
    io.given = &given;
    io.names = &gid;  // errors name the vehicles by their ids in the whole scene
    io.weights = false;  // once, after the layers have settled
    given.redo_y = given.redo_left = given.redo_right = true;
    if (error.empty()) {
      try {
        cone_graphs(local, cone_options, ConeSearch::sorted_y, cones, pool.get());
      } catch (const std::exception& e) {  // any: the other ranks must hear of it, not wait
        fail(t, e.what());
      }
    }
    bool compute = true;
    for (long round = 0;; ++round) {
      if (compute && error.empty()) {
        try {
          influence_graphs(local, cones, cone_options, io, graph, pool.get());
        } catch (const std::exception& e) {
          fail(t, e.what());
        }
      }
      auto pack_layers = [&](const std::vector<int>& sent, std::vector<double>& out) {
        out.clear();
        for (int k : sent) {
          const auto l = static_cast<std::size_t>(local_of_owned[static_cast<std::size_t>(k)]);
          const bool ok = error.empty();
          out.insert(out.end(), {ok ? double(graph.layer_y[l]) : -1.0, ok ? double(graph.layer_left[l]) : -1.0,
                                 ok ? double(graph.layer_right[l]) : -1.0});
        }
      };
      pack_layers(send_back, to_back);
      pack_layers(send_front, to_front);
      link.exchange(to_back, to_front, from_back, from_front);
      bool changed_in[3] = {false, false, false};  // Y, left, right
      for (std::size_t g = 0; g < ghost_local.size(); ++g) {
        const auto l = static_cast<std::size_t>(ghost_local[g]);
        const double* in = g < ghosts_back ? &from_back[3 * g] : &from_front[3 * (g - ghosts_back)];
        for (auto [list, q] : {std::pair{&given.y, 0}, {&given.left, 1}, {&given.right, 2}}) {
          const int value = static_cast<int>(in[q]);
          if ((*list)[l] != value) (*list)[l] = value, changed_in[q] = true;
        }
      }
      const bool changed = changed_in[0] || changed_in[1] || changed_in[2];
      given.redo_y = changed_in[0], given.redo_left = changed_in[1], given.redo_right = changed_in[2];
      std::vector<double> flags{changed ? 1.0 : 0.0, error.empty() ? 0.0 : 1.0};
      link.max_all(flags);
      ++traffic.layer_rounds;
      raise_if_any(t, flags[1]);
      if (flags[0] == 0) break;
      compute = changed;
      // On an acyclic graph the rounds are bounded by the times a path crosses a cut: at most
      // ranks along Y, and a path across the road has a bounded number of hops. Layers that
      // keep growing mean a cycle of cone edges through vehicles on both sides of a cut
      // (overlapping footprints with equal sides), which one rank reports as a cycle.
      if (round + 1 >= kMaxLayerRounds + 2L * ranks) {
        std::ostringstream msg;
        msg << "at t = " << t << " s: lane-less segments: the layers did not settle in " << round + 1
            << " rounds: a cycle of cone edges across a cut (overlapping footprints with equal sides)";
        throw std::invalid_argument(msg.str());  // on every rank alike: the flags are global
      }
    }
    reweight(graph, local, io.leader_y, o.min_distance, pool.get());
    for (std::size_t l = 0; l < total; ++l)
      known_layers[static_cast<std::size_t>(gid[l])] = {graph.layer_y[l], graph.layer_left[l], graph.layer_right[l]};
  };

  // The neighbour sets of owned vehicle k in global ids (the lists are sorted by local id, which
  // follows the global one).
  std::vector<int> set;
  auto neighbour_set = [&](std::size_t k) {
    set.clear();
    const auto l = static_cast<std::size_t>(local_of_owned[k]);
    for (const auto* lists : {&graph.y, &graph.left, &graph.right}) {
      for (const Influence& e : (*lists)[l]) set.push_back(e.from >= 0 ? gid[static_cast<std::size_t>(e.from)] : e.from);
      set.push_back(kListEnd);
    }
  };
  std::vector<double> my_switches;  // per update with changes: t, count, ids

  const LaneLessFrame frame{&graph, &rows, &row_of, &local.vehicles, scene.road.width};

  const LaneLessUpdates counts = lane_less_updates(o);
  const long updates = counts.updates, every = counts.every;
  double max_off_road = 0;
  prepare(0, false);
  sample(0);
  check_overlaps(0);
  build(0);
  for (std::size_t k = 0; k < owned.size(); ++k) neighbour_set(k), last_sets[k] = set;

  std::unique_ptr<Rk4Stages<Eigen::VectorXd>> stages;
  for (long u = 0; u < updates; ++u) {
    const double t0 = static_cast<double>(u) * o.step;
    const double t1 = std::min(o.duration, static_cast<double>(u + 1) * o.step);
    if (u > 0) {
      max_off_road = std::max(max_off_road, prepare(t0, true));
      check_overlaps(t0);
      build(t0);
      std::vector<int> changed;
      for (std::size_t k = 0; k < owned.size(); ++k) {
        neighbour_set(k);
        if (set != last_sets[k]) changed.push_back(owned[k]), last_sets[k] = set;
      }
      if (!changed.empty()) {
        my_switches.insert(my_switches.end(), {t0, static_cast<double>(changed.size())});
        my_switches.insert(my_switches.end(), changed.begin(), changed.end());
      }
    }
    // Step 4: RK4 with the ghosts' derivative rows from their owners at every stage.
    const auto k_owned = static_cast<Eigen::Index>(owned.size());
    if (!stages || stages->k1.size() != s.size()) stages = std::make_unique<Rk4Stages<Eigen::VectorXd>>(s.size());
    auto f = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& out) {
      const double leader = leader_at(t);
      if (pool) {
        pool->for_chunks(static_cast<std::size_t>(k_owned), kMinVehiclesPerChunk, [&](std::size_t b, std::size_t e) {
          lane_less_rhs_rows(frame, p, leader, x, out, static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(e));
        });
      } else {
        lane_less_rhs_rows(frame, p, leader, x, out, 0, k_owned);
      }
      auto pack = [&](const std::vector<int>& sent, std::vector<double>& buffer) {
        buffer.clear();
        for (int k : sent) buffer.insert(buffer.end(), out.data() + 4 * k, out.data() + 4 * k + 4);
      };
      pack(send_back, to_back);
      pack(send_front, to_front);
      link.exchange(to_back, to_front, from_back, from_front);
      double* ghost_rows = out.data() + 4 * k_owned;
      std::copy(from_back.begin(), from_back.end(), ghost_rows);
      std::copy(from_front.begin(), from_front.end(), ghost_rows + from_back.size());
    };
    const double h = (t1 - t0) / o.substeps;
    for (int q = 0; q < o.substeps; ++q) rk4_step_into(f, t0 + q * h, s, h, *stages);
    std::copy(s.data(), s.data() + 4 * k_owned, state.begin());
    ++trace.updates;
    trace.vehicle_updates += n;
    if ((every > 0 && (u + 1) % every == 0) || u + 1 == updates) sample(t1);
    if (u + 1 == updates) {
      prepare(t1, true);
      std::vector<double> flag{error.empty() ? 0.0 : 1.0};
      link.max_all(flag);
      raise_if_any(t1, flag[0]);
      check_overlaps(t1);
    }
  }
  traffic.owned_end = static_cast<long>(owned.size());

  // Switches, the largest reach off the road and every rank's traffic, on rank 0.
  std::vector<double> reduce{max_off_road};
  link.max_all(reduce);
  const auto switch_parts = link.gather(my_switches);
  traffic.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const SegmentTraffic& c = traffic;
  const auto traffic_parts = link.gather({double(c.rank), c.cut_back, c.cut_front, c.halo, double(c.owned_start),
                                          double(c.owned_end), double(c.migrated_in), double(c.ghosts),
                                          double(c.values_sent), double(c.messages), double(c.layer_rounds),
                                          c.seconds, c.link_seconds, c.cut_speed, double(c.halo_exchanges)});
  if (me == 0) {
    trace.max_off_road = reduce[0];
    for (int i = 0; i < n; ++i) trace.modelled.push_back(i);
    std::map<double, std::vector<int>> by_time;  // t of an update -> vehicles changed there
    for (const auto& part : switch_parts)
      for (std::size_t q = 0; q < part.size();) {
        auto& ids = by_time[part[q]];
        const auto m = static_cast<std::size_t>(part[q + 1]);
        for (std::size_t j = 0; j < m; ++j) ids.push_back(static_cast<int>(part[q + 2 + j]));
        q += 2 + m;
      }
    trace.interval_start.push_back(0);
    for (auto& [t, ids] : by_time) {
      std::sort(ids.begin(), ids.end());
      trace.switches.push_back({t, std::move(ids)});
      trace.interval_start.push_back(t);
    }
    for (const auto& v : traffic_parts) {
      SegmentTraffic r;
      r.rank = static_cast<int>(v[0]), r.cut_back = v[1], r.cut_front = v[2], r.halo = v[3];
      r.owned_start = static_cast<long>(v[4]), r.owned_end = static_cast<long>(v[5]);
      r.migrated_in = static_cast<long>(v[6]), r.ghosts = static_cast<long>(v[7]);
      r.values_sent = static_cast<long>(v[8]), r.messages = static_cast<long>(v[9]);
      r.layer_rounds = static_cast<long>(v[10]), r.seconds = v[11], r.link_seconds = v[12], r.cut_speed = v[13];
      r.halo_exchanges = static_cast<long>(v[14]);
      result.per_rank.push_back(r);
    }
  }
  return result;
}

}  // namespace mast::dynamics::traffic
