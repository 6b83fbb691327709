#pragma once
// Reads a family of switched modes, and the certificate options, from TOML (the input of
// `mast certify` and of the consensus experiments' certificates). docs/dwell_time.md has the
// schema; in short, either explicit matrices
//   [[modes]]
//   name = "fast"                        # optional
//   A = [[0.0, 1.0], [-10.0, -1.0]]      # square, by rows, 1/s
// or a generated family
//   [family]
//   kind = "consensus"                   # disagreement modes of (6.1), one per graph
//   form = "laplacian"                   # or "centroid"
//   damping = 1.0                        # gamma, 1/s
//   agents = 4
//   [[family.graphs]]
//   name = "path"
//   edges = [[0, 1], [1, 2], [2, 3]]     # agent ids 0..agents-1; or positions + family.range (m)
// or kind = "consensus_random" with agents, graphs, edge_probability and seed. An optional
// [certificate] table sets lyapunov, lmi, lower_bound (booleans), lmi_max_dimension,
// lmi_basis_degree, lmi_jump_image_levels and lower_bound_max_length.
#include <filesystem>
#include <string>

#include "mast/experiments/config/config_table.hpp"
#include "mast/problems/dwell_time/dwell_time_certificate.hpp"

namespace mast::experiments {

struct ModeFamilyConfig {
  problems::ModeFamily family;
  problems::DwellTimeCertificateOptions options;
};

/// Reads the [[modes]] / [family] and [certificate] keys of `table` (and no others: the caller
/// calls finish()). Throws InputError naming file:line, key, value and limit; a mode that is not
/// Hurwitz is named with its rightmost eigenvalue.
ModeFamilyConfig read_mode_family(const ConfigTable& table);

/// The [certificate] table: lyapunov, lmi, lower_bound (booleans), lmi_max_dimension,
/// lmi_basis_degree, lmi_jump_image_levels, lower_bound_max_length; absent keys keep the
/// defaults of DwellTimeCertificateOptions.
problems::DwellTimeCertificateOptions read_certificate_options(const ConfigTable& certificate);

/// A whole file: read_mode_family plus finish().
ModeFamilyConfig load_mode_family(const std::filesystem::path& file);

}  // namespace mast::experiments
