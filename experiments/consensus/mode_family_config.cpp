#include "mast/experiments/consensus/mode_family_config.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "mast/dynamics/graphs/random_graphs.hpp"
#include "mast/experiments/consensus/network_config.hpp"
#include "mast/problems/dwell_time/consensus_family.hpp"
#include "mast/problems/dwell_time/random_family.hpp"

namespace mast::experiments {
namespace {

Eigen::MatrixXd to_matrix(const std::vector<std::vector<double>>& rows) {
  Eigen::MatrixXd m(rows.size(), rows.front().size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c) m(r, c) = rows[r][c];
  return m;
}

problems::ModeFamily explicit_modes(const ConfigTable& t) {
  std::vector<Eigen::MatrixXd> modes;
  std::vector<std::string> names;
  for (const auto& m : t.tables("modes")) {
    const std::string name = m.string_or("name", "mode " + std::to_string(modes.size() + 1));
    Eigen::MatrixXd a = to_matrix(m.matrix("A"));
    if (a.rows() != a.cols()) {
      m.fail("A", "is " + std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + ", expected a square matrix");
    }
    if (!modes.empty() && a.rows() != modes.front().rows()) {
      m.fail("A", "is " + std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + "; every mode must be " +
                      std::to_string(modes.front().rows()) + "x" + std::to_string(modes.front().rows()) +
                      " like " + names.front());
    }
    try {
      problems::require_hurwitz(a, name);
    } catch (const std::invalid_argument& e) {
      m.fail("A", std::string("is rejected: ") + e.what());
    }
    modes.push_back(std::move(a));
    names.push_back(name);
  }
  return problems::mode_family(std::move(modes), std::move(names));
}

dynamics::CommunicationGraph graph_of(const ConfigTable& g, int agents, const std::optional<double>& range,
                                      const ConfigTable& family) {
  if (g.has("edges")) return dynamics::graph_from_edges(agents, consensus::read_edges(g, "edges", agents));
  const Eigen::MatrixX2d rows = consensus::read_points(g, "positions", agents);
  if (!range) family.fail("range", "is missing: graphs given by positions need family.range (m)");
  std::vector<Eigen::Vector2d> p;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) p.emplace_back(rows(i, 0), rows(i, 1));
  return dynamics::communication_graph(p, *range);
}

problems::ModeFamily generated_family(const ConfigTable& f) {
  const std::string kind = f.choice("kind", {"consensus", "consensus_random", "random"});
  if (kind == "random") {
    const int n = static_cast<int>(f.integer("dimension", Range::between(2, 200)));
    const int count = static_cast<int>(f.integer("modes", Range::between(2, 8)));
    std::mt19937_64 rng(static_cast<unsigned long long>(f.integer_or("seed", 1, Range::non_negative())));
    return problems::mode_family(problems::random_oscillatory_modes(rng, n, count));
  }
  const std::string form_name = f.choice_or("form", "laplacian", {"laplacian", "centroid"});
  const auto form = form_name == "laplacian" ? dynamics::InteractionForm::laplacian : dynamics::InteractionForm::centroid;
  const double damping = f.number("damping", Range::positive());
  const int agents = static_cast<int>(f.integer("agents", Range::between(2, 2000)));
  std::vector<dynamics::CommunicationGraph> graphs;
  std::vector<std::string> names;
  std::vector<std::string> where;
  if (kind == "consensus") {
    std::optional<double> range;
    if (f.has("range")) range = f.number("range", Range::positive());
    for (const auto& g : f.tables("graphs")) {
      names.push_back(g.string_or("name", "graph " + std::to_string(graphs.size() + 1)));
      graphs.push_back(graph_of(g, agents, range, f));
      where.push_back(g.where());
    }
  } else {
    const int count = static_cast<int>(f.integer("graphs", Range::between(1, 100)));
    const double q = f.number("edge_probability", Range::between(0, 1));
    std::mt19937_64 rng(static_cast<unsigned long long>(f.integer_or("seed", 1, Range::non_negative())));
    for (int k = 0; k < count; ++k) {
      graphs.push_back(dynamics::random_connected_graph(rng, agents, q));
      names.push_back("random graph " + std::to_string(k + 1));
      where.push_back(f.where("graphs"));
    }
  }
  try {
    return problems::consensus_family(graphs, form, damping, names);
  } catch (const std::invalid_argument& e) {
    // Name the graph's table in the file.
    const std::string m = e.what();
    for (std::size_t k = 0; k < names.size(); ++k)
      if (m.find(names[k] + " ") != std::string::npos) throw InputError(where[k] + ": " + m);
    throw InputError(f.where() + ": " + m);
  }
}

}  // namespace

problems::DwellTimeCertificateOptions read_certificate_options(const ConfigTable& o) {
  problems::DwellTimeCertificateOptions c;
  c.lyapunov = o.boolean_or("lyapunov", true);
  c.lmi = o.boolean_or("lmi", true);
  c.lower_bound = o.boolean_or("lower_bound", true);
  c.lmi_max_dimension = static_cast<int>(o.integer_or("lmi_max_dimension", c.lmi_max_dimension, Range::between(1, 200)));
  c.lmi_basis_degree = static_cast<int>(o.integer_or("lmi_basis_degree", c.lmi_basis_degree, Range::between(0, 20)));
  c.geromel_colaneri.jump_image_levels = static_cast<int>(
      o.integer_or("lmi_jump_image_levels", c.geromel_colaneri.jump_image_levels, Range::between(0, 4)));
  if (o.has("polynomial_degrees")) {
    c.polynomial_half_degrees.clear();
    const auto degrees = o.numbers("polynomial_degrees", Range::between(4, 12), 0, 5);
    for (std::size_t k = 0; k < degrees.size(); ++k) {
      if (degrees[k] != std::floor(degrees[k]) || static_cast<long long>(degrees[k]) % 2 != 0)
        o.fail_element("polynomial_degrees", {k}, "must be an even integer degree (degree 2 is the LMI)");
      c.polynomial_half_degrees.push_back(static_cast<int>(degrees[k]) / 2);
    }
  }
  c.time_limit_s = o.number_or("time_limit", 0, Range::non_negative());
  c.penalty.margin = o.number_or("penalty_margin", c.penalty.margin, Range::between(1e-12, 1e-2));
  c.polynomial_max_monomials = static_cast<int>(
      o.integer_or("polynomial_max_monomials", c.polynomial_max_monomials, Range::between(1, 200)));
  c.switching.max_length =
      static_cast<int>(o.integer_or("lower_bound_max_length", c.switching.max_length, Range::between(2, 8)));
  return c;
}

ModeFamilyConfig read_mode_family(const ConfigTable& t) {
  ModeFamilyConfig c;
  if (t.has("modes") == t.has("family")) {
    throw InputError(t.where() + ": give either [[modes]] (matrices) or [family] (a generated family), " +
                     (t.has("modes") ? "not both" : "found neither"));
  }
  c.family = t.has("modes") ? explicit_modes(t) : generated_family(t.table("family"));
  if (auto o = t.optional_table("certificate")) c.options = read_certificate_options(*o);
  return c;
}

ModeFamilyConfig load_mode_family(const std::filesystem::path& file) {
  const ConfigTable t = ConfigTable::load(file);
  ModeFamilyConfig c = read_mode_family(t);
  t.finish();
  return c;
}

}  // namespace mast::experiments
