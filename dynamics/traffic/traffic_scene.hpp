#pragma once
// Road and vehicles of the lane-less traffic model (thesis 7.2, 8.1).
//
// Frame: Y along the road (direction of travel), X across it, the left edge at x = 0 and the
// right edge at x = width (the road boundaries a_0^x and a_{n+1}^x of 7.2.2). A vehicle is an
// axis-aligned rectangle (its footprint) centred at (x, y): [x - w/2, x + w/2] x [y - l/2,
// y + l/2]; its driver looks from the middle of the front edge (forward cone) and from the
// middles of the two sides (lateral cones). Vehicles of the set M are modelled; those of M-bar
// (modelled = false) follow given trajectories, e.g. replayed from data (8.1).
#include <string>
#include <vector>

namespace mast::dynamics::traffic {

struct Road {
  double width = 12;  // m, d of 7.2.2 (the thesis's road: 12 m)
};

struct Vehicle {
  double x = 0, y = 0;          // m, centre of the footprint
  double vx = 0, vy = 0;        // m/s
  double length = 4.5;          // m, along Y, > 0
  double width = 1.8;           // m, along X, > 0
  int vehicle_class = 0;        // index into TrafficScene::class_names (0 when there are none)
  bool modelled = true;         // false: the set M-bar, trajectory given

  double front() const { return y + length / 2; }
  double rear() const { return y - length / 2; }
  double left() const { return x - width / 2; }
  double right() const { return x + width / 2; }
};

struct TrafficScene {
  Road road;
  std::vector<Vehicle> vehicles;
  std::vector<std::string> class_names;  // optional, e.g. {"car", "motorcycle"}

  int size() const { return static_cast<int>(vehicles.size()); }
};

/// Throws std::invalid_argument naming the vehicle, the quantity, its value and the limit when
/// the road width is not positive and finite, a coordinate or velocity is not finite, a length
/// or width is not positive, or (when on_road) a footprint leaves the road (x - w/2 < 0 or
/// x + w/2 > width). Inputs must be on the road; during a simulation the model (which tracks
/// centres, 7.3.3) may push a footprint slightly over an edge, which is measured, not an error.
void validate_scene(const TrafficScene& scene, bool on_road = true);

/// How far the footprints reach beyond the road edges (m, 0 when all are on the road), and the
/// first vehicle that reaches that far (-1 when all are on the road).
struct OffRoad {
  double reach = 0;
  int vehicle = -1;
};
OffRoad farthest_off_road(const TrafficScene& scene);

/// farthest_off_road(scene).reach.
double off_road(const TrafficScene& scene);

}  // namespace mast::dynamics::traffic
