#pragma once
// The JSON form of a dwell-time certificate, shared by `mast certify`, the experiments that
// certify the families they visit, and the Python module.
#include <nlohmann/json.hpp>

#include "mast/problems/dwell_time/dwell_time_certificate.hpp"

namespace mast::experiments {

/// The JSON of a certificate: keys morse, lyapunov, lmi, common_lyapunov, lower_bound, witness,
/// status (null where not computed), dwell_time, best, skipped and per-mode details.
nlohmann::json certificate_json(const problems::ModeFamily& family, const problems::DwellTimeCertificate& c);

/// {"stage_seconds": {stage: s}}: wall times, kept apart from certificate_json so that the results
/// of a run stay reproducible (for `mast certify --json` and the Python certify).
nlohmann::json certificate_timing_json(const problems::DwellTimeCertificate& c);

}  // namespace mast::experiments
