#pragma once
/// @file
/// Arm files: a serial arm's kinematics, joint limits, hand and base in YAML
/// (scenarios/robots/panda.yaml is the Franka Emika Panda).

#include <string>

#include "sagat/kinematics/arm.h"

namespace sagat::kinematics {

/// Reads an arm file (YAML):
///
///     name: panda
///     convention: modified_dh        # the only one supported
///     joints:                        # base to tip
///       - {name: panda_joint1, a: 0.0, d: 0.333, alpha: 0.0, lower: -2.8973, upper: 2.8973}
///       ...
///     flange: {d: 0.107}             # X_JₙF = TransZ(d)
///     hand: {position: [x, y, z], orientation: [qx, qy, qz, qw]}   # X_FE
///     base: {position: [x, y, z], orientation: [qx, qy, qz, qw]}   # X_WB
///     home: [q1, ..., qn]            # rad
///
/// @throws InputError naming the file, the field and the value for a missing or unreadable
///   file, a missing, unknown or malformed field, or a model ArmModel refuses.
ArmModel LoadArmModel(const std::string& path);

}  // namespace sagat::kinematics
