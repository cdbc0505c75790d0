#include "sagat/rendering/labels.h"

#include <cctype>

#include "sagat/common/error.h"

namespace sagat::rendering {
namespace {

constexpr const char* kPartNames[] = {"background", "table",   "object", "action_region",
                                      "target",     "gripper", "liquid"};
constexpr int kNumParts = 7;

}  // namespace

std::string LabelName(Label label) {
  if (label < kNumParts) return kPartNames[label];
  return std::to_string(label);
}

Label ParseLabel(const std::string& text, const std::string& what) {
  for (int i = 0; i < kNumParts; ++i) {
    if (text == kPartNames[i]) return static_cast<Label>(i);
  }
  bool digits = !text.empty() && text.size() <= 9;
  for (char c : text) digits = digits && std::isdigit(static_cast<unsigned char>(c));
  if (!digits) {
    ThrowInputError("", what,
                    "'" + text +
                        "' is neither a part name (background, table, object, action_region, "
                        "target, gripper, liquid) nor a non-negative integer below 10^9");
  }
  return static_cast<Label>(std::stoul(text));
}

}  // namespace sagat::rendering
