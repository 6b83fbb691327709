#pragma once
// The experiment kinds of thesis 8.3-8.4 identification:
//   traffic_fit              the lane-less model's parameters from real trajectories (CSV,
//                            Treiber's .FCdata, the Songdo drone CSV): calibration windows,
//                            validation windows, constant-velocity and IDM baselines, metrics
//                            (8.4)-(8.7), per-vehicle tables like Tables 8.2-8.3
//   traffic_fit_batch        every eligible vehicle of a recording fitted on its own (model,
//                            IDM, constant velocity), distributions by class, held-out vehicles
//   traffic_fit_sumo         SUMO's sublane model on a configured scene, its trajectories
//                            identified vehicle by vehicle as traffic_fit_batch does it
//   traffic_identifiability  synthetic data from known parameters with the thesis's camera
//                            noise, many seeds: coverage of the 2-sigma intervals and bias
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind traffic_fit_kind();
ExperimentKind traffic_identifiability_kind();
ExperimentKind traffic_fit_batch_kind();
ExperimentKind traffic_fit_sumo_kind();

/// `mast fit traffic`: the traffic_fit config at `config` with its [data] file replaced by
/// `data` (empty keeps the config's), read as `format` (empty: the config's). Returns the run's result
/// (outputs as in summary.json). Throws InputError for bad configs or data.
/// `solver`, when not empty, replaces the config's [fit] solver (and the IDM baseline's).
ExperimentResult run_traffic_fit(const std::filesystem::path& config, const std::string& data,
                                 const std::string& format = {}, nlohmann::json* inputs = nullptr,
                                 const std::string& solver = {});

}  // namespace mast::experiments
