#pragma once
// Versions of the numerical libraries this build links, for provenance records.
#include <string>
#include <utility>
#include <vector>

namespace mast::solvers {

/// {("cgal", "5.5.1"), ("csdp", "6.2.0-4+b1"), ("eigen", "3.4.0"), ("ipopt", "3.11.9"), ("nlopt", "2.7.1")};
/// CSDP's is its Debian package's version ("unknown" without one).
std::vector<std::pair<std::string, std::string>> library_versions();

}  // namespace mast::solvers
