// Min-max pursuit of thesis 5.5: the worst-case time of one link and the tree rule
// T* <= T_bar = max over links of the worst-case link time.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "mast/problems/consensus_tracking/pursuit_tree.hpp"
#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "python_convert.hpp"

namespace py = pybind11;

namespace mast::experiments::python {
namespace {

solvers::PursuitLink link_of(double follower, double parent) {
  solvers::PursuitLink link;
  link.follower_id = 1;
  link.parent_id = 0;
  link.accel_bound_follower = follower;
  link.accel_bound_parent = parent;
  solvers::validate_pursuit_link(link);
  return link;
}

py::dict link_time(double z, double zdot, double follower, double parent) {
  py::dict out = profile_dict(solvers::worst_case_capture(link_of(follower, parent), z, zdot));
  out["worst_case_time_s"] = out["duration_s"];  // the transfer of the relative state under b
  return out;
}

py::dict existence(double z0, double zdot0, double range, double follower, double parent) {
  const auto c = solvers::check_pursuit_existence(link_of(follower, parent), z0, zdot0, range);
  py::dict out;
  out["holds"] = c.holds();
  out["status"] = std::string(solvers::to_string(c.status));
  out["range_margin_m"] = c.range_margin;
  out["min_accel_bound_follower_mps2"] = c.min_accel_bound_follower;
  out["message"] = c.message;
  return out;
}

py::dict tree_bound(const std::vector<int>& parent, const std::vector<double>& accel_bound,
                    const std::vector<double>& position, const std::vector<double>& velocity) {
  problems::PursuitTree tree;
  tree.parent = parent;
  tree.accel_bound = accel_bound;
  tree.leader = -1;
  for (int i = 0; i < static_cast<int>(parent.size()); ++i) {
    if (parent[i] == -1) tree.leader = i;
  }
  if (position.size() != parent.size() || velocity.size() != parent.size()) {
    throw py::value_error("tree_time_bound: parent has " + std::to_string(parent.size()) +
                          " agents but position_m has " + std::to_string(position.size()) +
                          " and velocity_mps " + std::to_string(velocity.size()));
  }
  std::vector<problems::AxisState> states(parent.size());
  for (std::size_t i = 0; i < parent.size(); ++i) states[i] = {position[i], velocity[i]};
  problems::validate_pursuit_tree(tree);
  const auto b = problems::tree_time_bound(tree, states);
  py::list links;
  for (const auto& l : b.links) {
    py::dict d;
    d["follower"] = l.follower;
    d["parent"] = l.parent;
    d["worst_case_time_s"] = l.worst_case_time;
    d["first_arc_s"] = l.first_arc;
    d["first_sign"] = l.first_sign;
    d["certified"] = l.certified;
    links.append(d);
  }
  py::dict out;
  out["links"] = links;
  out["upper_bound_s"] = b.upper_bound;
  out["critical_follower"] = b.critical_follower;
  out["certified_lower_bound_s"] = b.certified_lower_bound;
  out["exact"] = b.exact();
  return out;
}

}  // namespace

void bind_pursuit(py::module_& m) {
  m.def("pursuit_link_time", &link_time, py::arg("z_m"), py::arg("zdot_mps"),
        py::arg("accel_bound_follower_mps2"), py::arg("accel_bound_parent_mps2"),
        R"(Worst-case capture time of one pursuit link under the min-max law (5.5)-(5.6): the parent
moves adversarially with |u_p| <= accel_bound_parent_mps2, the follower answers with
|u_i| <= accel_bound_follower_mps2; z_m, zdot_mps are the follower's position and velocity
relative to its parent. Returns worst_case_time_s, first_arc_s, second_arc_s, first_sign.
Raises ValueError unless accel_bound_follower_mps2 > accel_bound_parent_mps2 >= 0.)");
  m.def("pursuit_existence", &existence, py::arg("z0_m"), py::arg("zdot0_mps"), py::arg("range_m"),
        py::arg("accel_bound_follower_mps2"), py::arg("accel_bound_parent_mps2"),
        R"(The existence condition (5.8) of one link within communication range range_m, with the
smallest admissible follower bound (the bound must exceed it) and a message when it fails.)");
  m.def("tree_time_bound", &tree_bound, py::arg("parent"), py::arg("accel_bound_mps2"), py::arg("position_m"),
        py::arg("velocity_mps"),
        R"(The tree rule T* <= T_bar = max over links of the worst-case link time (thesis 5.5).

parent[i] is agent i's parent (-1 for the leader); accel_bound_mps2[i] its bound beta_i (each
follower's must exceed its parent's); position_m, velocity_mps the agents' states on one axis.
Returns the links (follower, parent, worst_case_time_s, first_arc_s, first_sign, certified),
upper_bound_s, critical_follower, certified_lower_bound_s and exact (T* = T_bar proven).)");
}

}  // namespace mast::experiments::python
