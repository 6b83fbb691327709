#include "mast/dynamics/protocol/ideal_exchange.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mast::dynamics::protocol {
namespace {

[[noreturn]] void reject(const std::string& field, double value, const std::string& limit) {
  std::ostringstream msg;
  msg << "ideal exchange: " << field << " = " << value << " must be " << limit;
  throw std::invalid_argument(msg.str());
}

}  // namespace

IdealExchange::IdealExchange(int agents, double period, double range)
    : period_(period), range_(range), log_(agents) {
  if (agents < 1) reject("agents", agents, ">= 1");
  if (!(period > 0) || !std::isfinite(period)) reject("period", period, "> 0 and finite (s)");
  if (!(range > 0)) reject("range", range, "> 0 (m)");
}

IdealExchange::IdealExchange(const CommunicationGraph& links, double period, double range)
    : IdealExchange(links.size(), period, range) {
  for (int i = 0; i < links.size(); ++i)
    for (int j : links.neighbours[static_cast<std::size_t>(i)])
      if (j < 0 || j >= links.size() || j == i || !links.adjacent(j, i))
        throw std::invalid_argument("ideal exchange: links: edge " + std::to_string(i) + " - " +
                                    std::to_string(j) + " is out of range, a self-loop or one-way");
  links_ = links;
}

bool IdealExchange::linked(int receiver, int sender, const Eigen::MatrixX2d& positions) const {
  if (links_ && !links_->adjacent(receiver, sender)) return false;
  return (positions.row(receiver) - positions.row(sender)).norm() <= range_;
}

std::vector<Delivery> IdealExchange::advance(double until, const Eigen::MatrixX2d& positions) {
  const int n = agents();
  if (positions.rows() != n)
    reject("positions rows", static_cast<double>(positions.rows()), "the agent count " + std::to_string(n));
  if (!(until > until_)) reject("until", until, "> the previous until (s)");
  std::vector<Delivery> out;
  // Half-open window [until_, until), with slack for k * period rounding at the boundary.
  for (double t = static_cast<double>(next_) * period_; t < until - 1e-9 * period_;
       t = static_cast<double>(++next_) * period_) {
    for (int j = 0; j < n; ++j) {
      ++log_.sent[static_cast<std::size_t>(j)];
      for (int i = 0; i < n; ++i) {
        if (i == j) continue;
        if (!linked(i, j, positions)) {
          ++log_.out_of_range;  // for a fixed graph: not a link of it
          continue;
        }
        Delivery d{i, j, t, t, positions.row(j).transpose()};
        log_.record(d);
        out.push_back(d);
      }
    }
  }
  until_ = until;
  log_.end = until;
  return out;
}

}  // namespace mast::dynamics::protocol
