#pragma once
// One vehicle of the batch identification: its calibration window (the vehicle modelled,
// every vehicle that comes within the cones' range ahead or behind replayed from the data),
// the lane-less model's free parameters fitted on it, the IDM calibrated on the same follower
// and constant-velocity extrapolation beside them, all three scored on the calibration window
// and on the validation window after it. The record is JSON (the batch commits it as one file
// and gathers the tables from those files), with the estimates' standard errors and
// identifiability flags of solvers/least_squares/uncertainty.hpp.
#include <nlohmann/json.hpp>

#include "mast/experiments/traffic_fit/batch_config.hpp"
#include "mast/experiments/traffic_fit/idm_record.hpp"
#include "mast/problems/traffic/idm_calibration.hpp"

namespace mast::experiments::traffic_fit {

/// The record of `w` (an entry of c.plan()): "id", "class", "set" ("fitting" or
/// "validation", by fitting::held_out), the windows, and either "skipped" (the reason: the
/// plan's, a window the data cannot make, or too few steps with a vehicle ahead) or the fits:
/// "status", "success", "estimate", "idm", "errors". Never throws for bad data: the reason is
/// recorded.
nlohmann::json fit_vehicle(const BatchConfig& c, const fitting::VehicleWindow& w);

/// Errors on the calibration ("cal") and validation ("val") windows of an eligible vehicle with
/// given parameters (the population's), from the observed initial state: "cal_model_x_rms_m",
/// "cal_model_y_rms_m", "cal_model_gap_relative", the same for "val" when there is a validation
/// window, and "cal_idm_y_rms_m", "cal_idm_gap_relative" (and "val_...") with the IDM baseline.
nlohmann::json predict_vehicle(const BatchConfig& c, const fitting::VehicleWindow& w,
                               const problems::TrafficParameterValues& model, const problems::IdmParameters& idm);

}  // namespace mast::experiments::traffic_fit
