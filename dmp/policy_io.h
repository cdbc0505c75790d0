#pragma once
/// @file
/// Policy files: versioned JSON holding the type, the parameters, the weights and the
/// provenance of the demonstration. Doubles are written in shortest round-trip form, so
/// loading a saved policy gives a bitwise-identical DmpPolicySpec.
///
/// Format (version 1):
///
///     {"format": "sagat-dmp-policy", "version": 1, "type": "discrete" | "rhythmic",
///      "parameters": {"alpha_z", "beta_z", "alpha_g", "alpha_x", "tau", "start_rest",
///                     "basis_width", "num_basis"},
///      "start": {"position": [x, y, z], "orientation": [qx, qy, qz, qw]},
///      "goal":  {...same; the anchor for a rhythmic policy...},
///      "amplitude": [ax, ay, az, arx, ary, arz],
///      "weights": {"x": [N], "y": [N], "z": [N], "rx": [N], "ry": [N], "rz": [N]},
///      "demo": {"path", "checksum", "num_samples", "duration"},
///      "fit": {"ridge", "smoothing_half_window", "smoothing_degree"}}
///
/// "start_rest" (s, DmpPolicySpec::start_rest) is optional when reading: files written before
/// it existed read as 0 (no rest), which is what they meant. Their weights were fitted without
/// the terminal conditions of DmpPolicy, so they end where they ended before, up to the
/// forcing now being zero past u = 1; refit them to reach their goals exactly.

#include <string>

#include "sagat/dmp/dmp_policy.h"

namespace sagat::dmp {

/// The file format version this build writes and reads.
inline constexpr int kPolicyFormatVersion = 1;

/// The policy as JSON text (indented, newline-terminated).
std::string PolicyToJson(const DmpPolicy& policy);

/// Parses policy JSON.
/// @param[in] file names the source in error messages ("" for none).
/// @throws InputError naming the file and the field for malformed JSON, a missing or
///   mistyped field, a wrong format or version, wrong array sizes or invalid values.
DmpPolicy PolicyFromJson(const std::string& text, const std::string& file = "");

/// Writes the policy atomically (complete or absent). @throws InputError if it cannot.
void SavePolicy(const std::string& path, const DmpPolicy& policy);

/// Reads a policy file. @throws InputError as PolicyFromJson, or if it cannot be read.
DmpPolicy LoadPolicy(const std::string& path);

}  // namespace sagat::dmp
