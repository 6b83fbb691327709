#pragma once
// The file form of Lyapunov certificates (problems/dwell_time/lyapunov_certificate.hpp), written
// by `mast certify --certificate` and read by `mast check-certificate`; docs/certificate_format.md
// describes it field by field.
//
// Matrix entries are JSON numbers. nlohmann::json writes a double as the shortest decimal that
// reads back as the same double, and reads decimals with correct rounding, so a certificate
// survives the file bit for bit (tests/experiments/test_lyapunov_certificate_json.cpp checks it,
// subnormals and extremes included). JSON has no NaN or infinity: writing one is refused.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mast/problems/dwell_time/lyapunov_certificate.hpp"

namespace mast::experiments {

inline constexpr const char* lyapunov_certificate_format = "mast-lyapunov-certificates";
inline constexpr int lyapunov_certificate_version = 1;

/// {"format", "version", "certificates": [...]}. Throws std::invalid_argument for a non-finite
/// entry (naming its JSON path) or a mode of another size than the first.
nlohmann::json lyapunov_certificates_json(const std::vector<problems::LyapunovCertificate>& certificates);

/// The certificates of a parsed file. Throws InputError naming `file`, the JSON path of the
/// offending value (e.g. certificates[0].p[1][2][3]), the value and what was expected.
std::vector<problems::LyapunovCertificate> lyapunov_certificates_from_json(const nlohmann::json& j,
                                                                           const std::string& file);

/// Writes the file atomically (write_file_atomically); IoError when it cannot.
void write_lyapunov_certificates(const std::filesystem::path& path,
                                 const std::vector<problems::LyapunovCertificate>& certificates);

/// Reads and parses the file: IoError when it cannot be read, InputError when it is not JSON
/// (with line and column) or not a certificate file.
std::vector<problems::LyapunovCertificate> read_lyapunov_certificates(const std::filesystem::path& path);

}  // namespace mast::experiments
