#include "mast/experiments/consensus_tracking/consensus_config.hpp"
#include "mast/experiments/results/json_number.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mast::experiments::consensus_tracking {

double read_k_theta(const ConfigTable& root) {
  return root.table("vehicle").number("k_theta_mps2_per_deg", Range{0.0, 10.0, false, true});
}

problems::SampledTreeOptions read_loop(const ConfigTable& root) {
  const ConfigTable loop = root.table("loop");
  problems::SampledTreeOptions o;
  o.sample_period = loop.number_or("sample_period_s", 0.01, Range{0.0, 10.0, false, true});
  o.duration = loop.number("duration_s", Range{0.0, 600.0, false, true});
  if (o.duration / o.sample_period > 1e7)
    loop.fail("duration_s", "gives more than 1e7 samples at sample_period_s");
  o.handoff = loop.boolean_or("handoff", true);
  o.handoff_radius = loop.number_or("handoff_radius_m", 0.1, Range::non_negative());
  o.consensus_position_tolerance =
      loop.number_or("consensus_position_tolerance_m", 0.1, Range::positive());
  o.consensus_velocity_tolerance =
      loop.number_or("consensus_velocity_tolerance_mps", 0.1, Range::positive());
  if (loop.has("communication_radius_m"))
    o.communication_radius = loop.number("communication_radius_m", Range::positive());
  if (auto pid = loop.optional_table("pid")) {
    o.pid.kp = pid->number_or("kp_per_s2", o.pid.kp, Range::non_negative());
    o.pid.ki = pid->number_or("ki_per_s3", o.pid.ki, Range::non_negative());
    o.pid.kd = pid->number_or("kd_per_s", o.pid.kd, Range::non_negative());
  }
  o.record_every = 1;
  return o;
}

nlohmann::json loop_inputs(const problems::SampledTreeOptions& o) {
  nlohmann::json j = {{"sample_period_s", o.sample_period},
                      {"duration_s", o.duration},
                      {"handoff", o.handoff},
                      {"handoff_radius_m", o.handoff_radius},
                      {"consensus_position_tolerance_m", o.consensus_position_tolerance},
                      {"consensus_velocity_tolerance_mps", o.consensus_velocity_tolerance},
                      {"pid", {{"kp_per_s2", o.pid.kp}, {"ki_per_s3", o.pid.ki}, {"kd_per_s", o.pid.kd}}}};
  j["communication_radius_m"] = number_or_null(std::isfinite(o.communication_radius)
                                                   ? o.communication_radius
                                                   : std::nan(""));
  return j;
}

dynamics::PiecewiseConstantInput read_leader_input(const ConfigTable& t, double bound) {
  dynamics::PiecewiseConstantInput u;
  if (t.has("switch_times_s")) u.switch_times = t.numbers("switch_times_s", Range::positive());
  u.values = t.has("accel_mps2") ? t.numbers("accel_mps2", Range::any(), 1) : std::vector<double>{0.0};
  try {
    u.validate("leader input", bound);
  } catch (const std::invalid_argument& e) {
    t.fail(t.has("accel_mps2") ? "accel_mps2" : "switch_times_s",
           std::string("is invalid: ") + e.what() + " (beta_0 = k_theta * leader pitch limit)");
  }
  return u;
}

nlohmann::json input_json(const dynamics::PiecewiseConstantInput& u) {
  return {{"switch_times_s", u.switch_times}, {"accel_mps2", u.values}};
}

namespace {

problems::AxisState read_state(const ConfigTable& t) {
  return {t.number("initial_m", Range::any()), t.number_or("initial_velocity_mps", 0.0, Range::any())};
}

}  // namespace

PairConfig read_pair(const ConfigTable& root) {
  PairConfig c;
  c.k_theta = read_k_theta(root);
  c.loop = read_loop(root);
  const ConfigTable leader = root.table("leader"), follower = root.table("follower");
  c.leader_pitch_deg = leader.number("pitch_limit_deg", Range::between(0.0, 45.0));
  c.follower_pitch_deg = follower.number("pitch_limit_deg", Range{0.0, 45.0, false, true});
  if (!(c.follower_pitch_deg > c.leader_pitch_deg))
    follower.fail("pitch_limit_deg", "must exceed the leader's pitch_limit_deg (" +
                                         std::to_string(c.leader_pitch_deg) +
                                         "): the law (5.5) needs beta_i > beta_p");
  c.leader = read_state(leader);
  c.follower = read_state(follower);
  c.offset = follower.number_or("offset_m", 0.0, Range::any());
  c.leader_input = read_leader_input(leader, c.leader_bound());
  try {
    problems::SampledTreeSimulation check(c.setup(), c.loop);  // tree, range and options
  } catch (const std::invalid_argument& e) {
    follower.fail("initial_m", std::string("gives an invalid leader-follower pair: ") + e.what());
  }
  return c;
}

problems::SampledTreeSetup PairConfig::setup() const {
  problems::SampledTreeSetup s;
  s.tree = {0, {-1, 0}, {leader_bound(), follower_bound()}};
  s.initial = {leader, follower};
  s.offset = {0.0, offset};
  s.leader_input = leader_input;
  return s;
}

nlohmann::json PairConfig::inputs() const {
  return {{"vehicle", {{"k_theta_mps2_per_deg", k_theta}}},
          {"leader", {{"pitch_limit_deg", leader_pitch_deg},
                      {"accel_bound_mps2", leader_bound()},
                      {"initial_m", leader.position},
                      {"initial_velocity_mps", leader.velocity},
                      {"input", input_json(leader_input)}}},
          {"follower", {{"pitch_limit_deg", follower_pitch_deg},
                        {"accel_bound_mps2", follower_bound()},
                        {"initial_m", follower.position},
                        {"initial_velocity_mps", follower.velocity},
                        {"offset_m", offset}}},
          {"loop", loop_inputs(loop)}};
}


}  // namespace mast::experiments::consensus_tracking
