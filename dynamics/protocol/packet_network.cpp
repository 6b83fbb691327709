#include "mast/dynamics/protocol/packet_network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mast::dynamics::protocol {

TrafficLog::TrafficLog(int n)
    : sent(static_cast<std::size_t>(std::max(n, 0)), 0),
      received(Eigen::Matrix<long, Eigen::Dynamic, Eigen::Dynamic>::Zero(std::max(n, 0), std::max(n, 0))),
      last_delivery(Eigen::MatrixXd::Constant(std::max(n, 0), std::max(n, 0), NAN)),
      worst_outage(Eigen::MatrixXd::Zero(std::max(n, 0), std::max(n, 0))) {}

void TrafficLog::record(const Delivery& d) {
  const int n = agents();
  if (d.receiver < 0 || d.sender < 0 || d.receiver >= n || d.sender >= n || d.receiver == d.sender)
    throw std::invalid_argument("traffic log: delivery " + std::to_string(d.sender) + " -> " + std::to_string(d.receiver) + " outside the agents");
  ++received(d.receiver, d.sender);
  latency.push_back(d.received - d.sampled);
  double& last = last_delivery(d.receiver, d.sender);
  if (!std::isnan(last)) {  // the wait for a first packet is latency, not an outage
    outages.push_back(d.received - last);
    worst_outage(d.receiver, d.sender) = std::max(worst_outage(d.receiver, d.sender), d.received - last);
  }
  last = d.received;
}

double TrafficLog::worst_outage_until_end() const {
  double worst = 0;
  for (int i = 0; i < agents(); ++i)
    for (int j = 0; j < agents(); ++j)
      if (i != j && !std::isnan(last_delivery(i, j)))
        worst = std::max({worst, worst_outage(i, j), end - last_delivery(i, j)});
  return worst;
}

std::vector<double> transmission_efficiency(const TrafficLog& log) {
  if (log.agents() < 1 || log.sent[0] == 0)
    throw std::invalid_argument("transmission efficiency (6.5): node 1 transmitted no data packet");
  std::vector<double> eta;
  for (long s : log.sent) eta.push_back(static_cast<double>(s) / static_cast<double>(log.sent[0]));
  return eta;
}

std::vector<double> reception_efficiency(const TrafficLog& log) {
  const int n = log.agents();
  std::vector<double> eta(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    int senders = 0;
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      if (j == i || log.sent[static_cast<std::size_t>(j)] == 0) continue;
      ++senders;
      sum += static_cast<double>(log.received(i, j)) / static_cast<double>(log.sent[static_cast<std::size_t>(j)]);
    }
    eta[static_cast<std::size_t>(i)] = senders > 0 ? sum / senders : NAN;
  }
  return eta;
}

EfficiencySummary summarise_efficiency(const std::vector<TrafficLog>& runs) {
  EfficiencySummary s;
  s.runs = static_cast<int>(runs.size());
  if (runs.empty()) return s;
  std::vector<double> t, r;
  for (const auto& log : runs) {
    const auto et = transmission_efficiency(log), er = reception_efficiency(log);
    double st = 0, sr = 0;
    for (double x : et) st += x;
    for (double x : er) sr += x;
    t.push_back(st / static_cast<double>(et.size()));
    r.push_back(sr / static_cast<double>(er.size()));
  }
  auto mean_sd = [](const std::vector<double>& v, double& mean, double& sd) {
    mean = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double ss = 0;
    for (double x : v) ss += (x - mean) * (x - mean);
    sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  };
  mean_sd(t, s.eta_t, s.eta_t_sd);
  mean_sd(r, s.eta_r, s.eta_r_sd);
  return s;
}

}  // namespace mast::dynamics::protocol
