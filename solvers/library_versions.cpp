#include "mast/solvers/library_versions.hpp"

#include <CGAL/version.h>
#include <Eigen/Core>
#include <IpoptConfig.h>
#include <nlopt.h>

#include "csdp_version.hpp"  // generated: MAST_CSDP_VERSION

namespace mast::solvers {

std::vector<std::pair<std::string, std::string>> library_versions() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  const auto dotted = [](int a, int b, int c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  return {{"cgal", CGAL_VERSION_STR},
          {"csdp", MAST_CSDP_VERSION},
          {"eigen", dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"ipopt", IPOPT_VERSION},
          {"nlopt", dotted(major, minor, bugfix)}};
}

}  // namespace mast::solvers
