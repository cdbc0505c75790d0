#pragma once
/// @file
/// Camera description files (YAML). Every field is optional:
/// @code
///   camera:                      # optional wrapper: the fields may also sit at the top level
///     width: 320                 # pixels
///     height: 240
///     fx: 262.5                  # pixels; default 525 · width / 640 (Kinect, scaled)
///     fy: 262.5                  # pixels; default 525 · height / 480
///     cx: 159.5                  # pixels; default (width − 1) / 2
///     cy: 119.5                  # pixels; default (height − 1) / 2
///     near: 0.05                 # metres along the optical axis
///     far: 5.0
///     pose:                      # the camera pose in the world, ROS order
///       position: [-0.55, 0, 0.70]
///       orientation: [qx, qy, qz, qw]
///       frame: optical           # optical (z forward, x right, y down; the default) or
///                                # opengl (x right, y up, looking along −z)
///     look_at:                   # instead of pose
///       eye: [-0.55, 0, 0.70]
///       target: [0.12, 0, 0]
///       up: [0, 0, 1]            # default +z
/// @endcode
/// Without pose or look_at the camera sits at rendering::DefaultCameraPose().

#include <string>

#include "sagat/rendering/camera.h"

namespace sagat::scenarios {

/// Reads a camera file.
/// @throws InputError naming the file, the field and the value: unreadable file, bad YAML,
///   an unknown key, a non-number, a non-positive size or focal length, far ≤ near, both pose
///   and look_at, a bad quaternion or look-at.
rendering::Camera ReadCameraFile(const std::string& path);

/// Parses camera YAML text (the same format). `source` names the text in errors; `field_prefix`
/// (e.g. "camera") is put before field names when the camera is part of a larger file.
/// @throws InputError as ReadCameraFile().
rendering::Camera ParseCameraYaml(const std::string& text, const std::string& source,
                                  const std::string& field_prefix = "");

}  // namespace sagat::scenarios
