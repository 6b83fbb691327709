#include "python_convert.hpp"

#include <pybind11/stl.h>

#include <stdexcept>
#include "mast/common/text.hpp"

namespace py = pybind11;

namespace mast::experiments::python {

py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

py::array_t<double> to_numpy(const std::vector<double>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  auto w = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  return out;
}

namespace {

// The fields the NLP and least-squares results share.
template <class R>
py::dict common_result_fields(const R& r) {
  py::dict d;
  d["status"] = std::string(solvers::to_string(r.status));
  d["success"] = r.success();
  d["solver"] = r.solver;
  d["solver_code"] = r.solver_code;
  d["solver_message"] = r.solver_message;
  d["message"] = r.message;
  d["x"] = to_numpy(r.x);
  d["iterations"] = r.iterations;
  d["wall_time_s"] = r.wall_time_s;
  return d;
}

}  // namespace

py::dict result_dict(const solvers::Result& r) {
  py::dict d = common_result_fields(r);
  d["f"] = r.f;
  d["max_violation"] = r.max_violation;
  d["worst_constraint"] = r.worst_constraint;
  d["evaluations"] = r.evaluations;
  return d;
}

py::dict result_dict(const solvers::LeastSquaresResult& r) {
  py::dict d = common_result_fields(r);
  d["cost"] = r.cost;
  d["residual_evaluations"] = r.residual_evaluations;
  d["jacobian_evaluations"] = r.jacobian_evaluations;
  return d;
}

py::dict profile_dict(const solvers::TransferProfile& p) {
  py::dict out;
  out["duration_s"] = p.duration;
  out["switch_time_s"] = p.switch_time;
  out["first_sign"] = p.first_sign;
  out["first_arc_s"] = p.first_arc;
  out["second_arc_s"] = p.second_arc;
  out["peak_velocity_mps"] = p.peak_velocity;
  return out;
}

py::dict table_dict(const common::CsvTable& table) {
  py::dict d;
  for (const auto& name : table.columns()) {
    if (table.is_text(name)) d[py::str(name)] = py::cast(table.text_column(name));  // a list of str
    else d[py::str(name)] = to_numpy(table.column(name));
  }
  return d;
}

Eigen::MatrixXd square_matrix(const py::handle& obj, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw py::value_error(what + ": not convertible to a float array");
  if (a.ndim() != 2 || a.shape(0) != a.shape(1) || a.shape(0) == 0) {
    std::vector<std::string> dims;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) dims.push_back(std::to_string(a.shape(i)));
    throw py::value_error(what + ": shape (" + common::join(dims) + (a.ndim() == 1 ? ",)" : ")") +
                          " is not a non-empty square matrix");
  }
  const auto r = a.unchecked<2>();
  Eigen::MatrixXd m(a.shape(0), a.shape(1));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j) m(i, j) = r(i, j);
  return m;
}

}  // namespace mast::experiments::python
