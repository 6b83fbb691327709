#pragma once
// Numbers in summary.json: JSON has no NaN or infinity, so a quantity a run did not reach (NaN)
// or could not bound (infinite) is written as null.
#include <cmath>
#include <nlohmann/json.hpp>

namespace mast::experiments {

inline nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace mast::experiments
