#pragma once
// Conversions shared by the bindings: NumPy arrays from Eigen and std vectors (copies: results
// are small next to the work that made them), the NLP result as a dict, and CSV tables as dicts
// of column arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mast/common/csv_table.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"
#include "mast/solvers/nlp/result.hpp"

namespace mast::experiments::python {

pybind11::array_t<double> to_numpy(const Eigen::VectorXd& v);
pybind11::array_t<double> to_numpy(const std::vector<double>& v);
pybind11::array_t<double> to_numpy(const Eigen::MatrixXd& m);

/// Keys status, success, solver, solver_code, solver_message, message, x, f, max_violation,
/// worst_constraint, iterations, evaluations, wall_time_s.
pybind11::dict result_dict(const solvers::Result& r);
pybind11::dict result_dict(const solvers::LeastSquaresResult& r);

/// duration_s, switch_time_s, first_sign, first_arc_s, second_arc_s, peak_velocity_mps.
pybind11::dict profile_dict(const solvers::TransferProfile& p);

/// {column name: float64 array}.
pybind11::dict table_dict(const common::CsvTable& table);

/// A square float64 matrix from any array-like, or ValueError naming `what` and the shape.
Eigen::MatrixXd square_matrix(const pybind11::handle& obj, const std::string& what);

}  // namespace mast::experiments::python
