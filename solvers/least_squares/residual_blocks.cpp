#include "mast/solvers/least_squares/residual_blocks.hpp"

namespace mast::solvers {
namespace {

class FunctionResiduals final : public ResidualBlock {
 public:
  FunctionResiduals(std::string name, std::vector<std::string> touched, int rows, ResidualFunction f)
      : ResidualBlock(std::move(name), std::move(touched), rows), f_(std::move(f)) {}
  void evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> r, std::vector<Eigen::MatrixXd>* jacobians) const override {
    f_(x, r, jacobians);
  }

 private:
  ResidualFunction f_;
};

}  // namespace

std::shared_ptr<const ResidualBlock> function_residuals(std::string name, std::vector<std::string> touched,
                                                        int rows, ResidualFunction f) {
  return std::make_shared<FunctionResiduals>(std::move(name), std::move(touched), rows, std::move(f));
}

}  // namespace mast::solvers
