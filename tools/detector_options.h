#pragma once
// The options that say how a candidates file is read, shared by every command that reads one
// (candidates, score, transfer, spill): --format and the detector conventions --tool-offset,
// --detector-frame and --closing-axis.

#include <limits>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/scenarios/candidates.h"

namespace sagat::tools {

struct DetectorArgs {
  std::string format = "sagat", detector_frame, closing_axis = "x";
  double tool_offset = std::numeric_limits<double>::quiet_NaN();

  scenarios::CandidateFormat Format() const { return scenarios::ParseCandidateFormat(format); }

  // @throws InputError naming the option for a bad closing axis or detector frame.
  scenarios::DetectorImport Import() const {
    scenarios::DetectorImport import;
    import.tool_offset = tool_offset;
    if (closing_axis != "x" && closing_axis != "y") {
      ThrowInputError("", "--closing-axis", "must be x or y, got '" + closing_axis + "'");
    }
    import.closing_axis = closing_axis[0];
    if (!detector_frame.empty()) import.X_OD = ParsePose(detector_frame, "--detector-frame");
    return import;
  }
};

// Registers --format, --tool-offset, --detector-frame and --closing-axis; `file_option` names
// the option whose file they describe (e.g. "--from").
inline void AddDetectorOptions(CLI::App* cmd, DetectorArgs* args, const std::string& file_option) {
  cmd->add_option("--format", args->format,
                  "format of " + file_option +
                      ": sagat (JSON), contact_graspnet (4x4 + score + width per line), "
                      "contact_graspnet_npz (Contact-GraspNet .npz: pred_grasps_cam, scores, "
                      "gripper_openings), gpd (position, approach, binormal, axis, width, score "
                      "per line), graspnet_npy (GraspNet-1Billion N x 17 .npy)")
      ->capture_default_str();
  cmd->add_option("--tool-offset", args->tool_offset,
                  "m from the detector's hand origin to the grasp centre along its approach "
                  "(default: contact_graspnet 0.1034, gpd and graspnet_npy 0)");
  cmd->add_option(
      "--detector-frame", args->detector_frame,
      "pose of the detector's frame in the object frame, \"x y z qx qy qz qw\" (default identity)");
  cmd->add_option("--closing-axis", args->closing_axis,
                  "contact_graspnet: the hand axis that closes, x or y")
      ->capture_default_str();
}

}  // namespace sagat::tools
