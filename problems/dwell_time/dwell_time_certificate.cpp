#include "mast/problems/dwell_time/dwell_time_certificate.hpp"

#include <algorithm>
#include <Eigen/Cholesky>
#include <chrono>
#include <stdexcept>

#include "mast/problems/dwell_time/power_vector.hpp"

namespace mast::problems {
namespace {

/// A bound's options with the certificate's time limit and progress callback where it sets none.
template <class Options>
Options inheriting(Options b, const DwellTimeCertificateOptions& o) {
  if (b.time_limit_s <= 0) b.time_limit_s = o.time_limit_s;
  if constexpr (requires { b.on_step; })
    if (!b.on_step) b.on_step = o.on_step;
  return b;
}

}  // namespace

DwellTimeCertificate certify_dwell_time(const ModeFamily& family, const DwellTimeCertificateOptions& o) {
  ModeFamily checked = mode_family(family.modes, family.names);  // validates sizes, Hurwitz; names
  checked.blocks = family.blocks;
  checked.block_bases = family.block_bases;
  checked.second_order = family.second_order;
  DwellTimeCertificate c;
  const auto& modes = checked.modes;
  const auto& names = checked.names;
  const bool has_blocks = checked.blocks.size() == modes.size();
  std::string stage_name;
  auto stage_start = std::chrono::steady_clock::now();
  const auto close_stage = [&] {
    const auto now = std::chrono::steady_clock::now();
    if (!c.stage_seconds.empty()) c.stage_seconds.back().second = std::chrono::duration<double>(now - stage_start).count();
    stage_start = now;
  };
  const auto stage = [&](const char* name) {
    close_stage();
    c.stage_seconds.emplace_back(name, 0.0);
    if (o.on_stage) o.on_stage(name);
  };
  // (a) Morse, on the blocks when the modes split.
  c.morse.dwell_time = 0;
  stage("morse");
  for (std::size_t s = 0; s < modes.size(); ++s) {
    c.morse.modes.push_back(has_blocks ? morse_bound_of_blocks(checked.blocks[s], names[s])
                                       : morse_bound(modes[s], names[s]));
    c.morse.dwell_time = std::max(c.morse.dwell_time, c.morse.modes.back().dwell_time);
  }
  c.dwell_time = c.morse.dwell_time;
  c.best = "morse";
  const auto improve = [&](double t, const char* name) {
    if (t < c.dwell_time) c.dwell_time = t, c.best = name;
  };
  // (b) Lyapunov version.
  if (o.lyapunov) {
    stage("lyapunov");
    c.lyapunov = lyapunov_bound(checked, o.lmi_max_dimension);
    improve(c.lyapunov->dwell_time, "lyapunov");
  }
  // (c), (d) LMIs: full within the size CSDP handles quickly, over a basis above it.
  const bool full_lmi = checked.dimension() <= o.lmi_max_dimension;
  const bool basis_lmi = !full_lmi && checked.second_order.size() == modes.size();
  const bool penalty_lmi = !full_lmi && !basis_lmi && checked.dimension() <= o.penalty_max_dimension && modes.size() > 1;
  const auto cut_short = [&](const std::string& what, double t) {
    c.skipped.push_back(what + ": cut short by time_limit = " + std::to_string(o.time_limit_s) + " s; the bound " +
                        std::to_string(t) + " s is certified but not bisected to its tolerance");
  };
  if (o.lmi && penalty_lmi) {
    PenaltyLmiOptions g = inheriting(o.penalty, o);
    if (g.upper_bound <= 0) g.upper_bound = c.dwell_time;
    stage("lmi");
    try {
      auto b = geromel_colaneri_penalty_bound(modes, g, names);
      c.lmi = std::move(b.bound);
      c.lmi_basis = "full, by L-BFGS on the LMI penalty (dimension " + std::to_string(checked.dimension()) +
                    " is above lmi_max_dimension = " + std::to_string(o.lmi_max_dimension) + ")";
      if (b.cut_short) cut_short("lmi", c.lmi->dwell_time);
      improve(c.lmi->dwell_time, "lmi");
    } catch (const std::runtime_error& e) {
      c.skipped.push_back(std::string("lmi: ") + e.what());
    }
    c.skipped.push_back("common_lyapunov: not run above lmi_max_dimension without second-order structure");
  } else if (o.lmi && (full_lmi || basis_lmi)) {
    GeromelColaneriOptions g = inheriting(o.geromel_colaneri, o);
    c.lmi_basis = "full";
    if (basis_lmi) {
      g.basis = second_order_bases(checked, o.lmi_basis_degree);
      g.relative_tolerance = std::max(g.relative_tolerance, o.lmi_basis_relative_tolerance);
    }
    stage("common lyapunov");
    c.common_lyapunov = common_lyapunov(modes, g, names);
    if (c.common_lyapunov->feasible) {
      improve(0, "common_lyapunov");
    } else if (modes.size() > 1) {
      if (g.upper_bound <= 0) g.upper_bound = c.dwell_time;
      stage("lmi");
      try {
        c.lmi = geromel_colaneri_bound(modes, g, names);
        if (c.lmi->cut_short) cut_short("lmi", c.lmi->dwell_time);
        improve(c.lmi->dwell_time, "lmi");
      } catch (const std::runtime_error& e) {
        c.skipped.push_back(std::string("lmi: ") + e.what());
      }
    }
    if (basis_lmi) {
      // The sizes per P_i are those of the certified solve (the jump images depend on T).
      const int n = checked.dimension();
      c.lmi_basis = "second-order basis: degree " + std::to_string(o.lmi_basis_degree) + ", " +
                    std::to_string(g.jump_image_levels) + " round(s) of jump images, unknowns per P_i:";
      if (c.lmi)
        for (std::size_t u : c.lmi->certificate.unknowns) c.lmi_basis += " " + std::to_string(u);
      else
        c.lmi_basis += c.common_lyapunov->feasible ? " none (a common P certifies)" : " not solved";
      c.lmi_basis += " (full: " + std::to_string(n * (n + 1) / 2) + "); common P: " +
                     std::to_string(g.basis.common.size());
    }
  } else if (o.lmi && modes.size() > 1) {
    c.skipped.push_back("lmi and common_lyapunov: state dimension " + std::to_string(checked.dimension()) +
                        " is above penalty_max_dimension = " + std::to_string(o.penalty_max_dimension) +
                        " and the modes have no second-order structure for a smaller basis");
  }
  if (modes.size() == 1) {
    // One mode, no switching: any Hurwitz mode is stable "with dwell time 0".
    improve(0, "single_mode");
  }
  // (e) Lower bound, searched below the best upper bound.
  if (o.lower_bound && modes.size() > 1 && c.dwell_time > 0) {
    SwitchingLowerBoundOptions s = o.switching;
    s.tau_max = c.dwell_time;
    if (checked.dimension() > o.lmi_max_dimension) {
      // Each evaluation costs matrix exponentials and an eigenvalue problem of the full
      // dimension: a smaller search, stated in the certificate.
      s.max_length = std::min(s.max_length, 2);
      s.global_evaluations = std::min(s.global_evaluations, 100);
      s.local_evaluations = std::min(s.local_evaluations, 50);
      s.random_starts = 0;
      s.probes = std::min(s.probes, 6);
      c.skipped.push_back("lower_bound: reduced search (cycles of 2, 150 evaluations per cycle, 6 probes) above "
                          "lmi_max_dimension");
    }
    s = inheriting(std::move(s), o);
    stage("lower bound");
    c.lower_bound = switching_lower_bound(modes, s, names);
    if (c.lower_bound->cut_short)
      c.skipped.push_back("lower_bound: cut short by time_limit = " + std::to_string(o.time_limit_s) + " s; " +
                          std::to_string(c.lower_bound->dwell_time) + " s is witnessed but not bisected to its tolerance");
  }
  // Polynomial Lyapunov functions: bisected between the witnessed lower bound and the best upper
  // bound so far (a certificate at degree 2 lifts to every degree), for the degrees whose power
  // vector is small enough.
  if (full_lmi && c.lmi && modes.size() > 1) {
    const int n = checked.dimension();
    // z = U x with U'U the mean of the LMI's P_i: the quadratic certificate is near |z|^2.
    Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(n, n);
    for (const auto& p : c.lmi->certificate.p) mean += p / static_cast<double>(c.lmi->certificate.p.size());
    const Eigen::LLT<Eigen::MatrixXd> llt(mean);
    const Eigen::MatrixXd lmi_coordinates = llt.info() == Eigen::Success ? Eigen::MatrixXd(llt.matrixU()) : Eigen::MatrixXd();
    for (int half : o.polynomial_half_degrees) {
      if (half < 2) continue;
      const auto size = power_vector_size(n, half);
      if (size > static_cast<std::uint64_t>(o.polynomial_max_monomials)) {
        c.skipped.push_back("polynomial degree " + std::to_string(2 * half) + ": " + std::to_string(size) +
                            " monomials is above polynomial_max_monomials = " +
                            std::to_string(o.polynomial_max_monomials));
        continue;
      }
      PolynomialLyapunovOptions p = inheriting(o.polynomial, o);
      p.upper_bound = c.dwell_time;
      p.lower_bound = c.lower_bound && c.lower_bound->found ? c.lower_bound->dwell_time : 0;
      if (p.coordinates.size() == 0 && c.lmi->certificate.certified) p.coordinates = lmi_coordinates;
      stage_name = "polynomial degree " + std::to_string(2 * half);
      stage(stage_name.c_str());
      try {
        c.polynomial.push_back(polynomial_lyapunov_bound(modes, half, p, names));
        if (c.polynomial.back().cut_short) cut_short(stage_name, c.polynomial.back().dwell_time);
        improve(c.polynomial.back().dwell_time, "polynomial");
      } catch (const std::runtime_error& e) {
        c.skipped.push_back(stage_name + ": " + e.what());
      }
    }
  }
  close_stage();
  if (c.dwell_time == 0) c.status = "stable under arbitrary switching";
  else if (c.lower_bound && c.lower_bound->found) c.status = "dwell time certified; faster switching can be unstable";
  else c.status = "dwell time certified";
  return c;
}

}  // namespace mast::problems
