#pragma once
/// @file
/// Part labels of the label image. The values are fixed: rollout records store them.

#include <cstdint>
#include <string>

namespace sagat::rendering {

/// One scene label per pixel of the label image. Values 0–6 are the parts below; a scene may
/// use further values (7 and up) for its own parts.
using Label = std::uint32_t;

/// The parts every scene shares. Stored in records: never renumber.
enum class PartLabel : Label {
  kBackground = 0,    ///< nothing drawn (also the label of cleared pixels)
  kTable = 1,         ///< the table slab
  kObject = 2,        ///< the object's body
  kActionRegion = 3,  ///< the task's action region (a mug's opening as a cap mesh, a spoon's bowl)
  kTarget = 4,        ///< the pour target receptacle
  kGripper = 5,       ///< the gripper
  kLiquid = 6,        ///< liquid particles
};

/// The numeric label of a part.
constexpr Label ToLabel(PartLabel part) { return static_cast<Label>(part); }

/// "background", "table", "object", "action_region", "target", "gripper", "liquid", or the
/// decimal value for other labels.
std::string LabelName(Label label);

/// Inverse of LabelName(): a part name or a non-negative decimal integer.
/// @throws InputError naming `what` and the text if it is neither.
Label ParseLabel(const std::string& text, const std::string& what = "label");

}  // namespace sagat::rendering
