#include "mast/experiments/traffic_fit/idm_record.hpp"

#include <string>

#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments::traffic_fit {

nlohmann::json idm_record(const fitting::IdmEstimate& idm) {
  nlohmann::json j = {{"status", std::string(solvers::to_string(idm.solve.status))},
                      {"success", idm.success()},
                      {"evaluations", idm.total_evaluations}};
  for (int k = 0; k < problems::kIdmParameters; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    j["values"][kIdmKeysWithUnits[kk]] = idm.values(k);
    j["stderr"][kIdmKeysWithUnits[kk]] = number_or_null(idm.stderrs(k));
    j["flags"][kIdmKeysWithUnits[kk]] =
        idm.uncertainty.flags.size() > kk ? std::string(solvers::to_string(idm.uncertainty.flags[kk])) : std::string("none");
  }
  return j;
}

}  // namespace mast::experiments::traffic_fit
