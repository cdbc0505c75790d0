#pragma once
/// @file
/// Procedural container families (cups, mugs, glasses, bowls, wine glasses, spoons), built as
/// revolved walls plus boxes (see physics/geometry.h). Object frame: origin at the centre of
/// the base, z up the axis, a handle along +x.

#include <string>

#include "physics/geometry.h"

namespace sagat::physics {

/// A handle of three bars: two arms leaving the wall at heights z_low and z_high and a grip
/// joining them `reach` outside the wall (m).
struct HandleParams {
  double reach = 0.03;
  double z_low = 0.02;
  double z_high = 0.075;
  double thickness = 0.01;  ///< bar cross-section in the x–z plane
  double width = 0.012;     ///< bar extent along y
};

/// A stem and a foot below the cup (a wine glass).
struct StemParams {
  double height = 0.08;
  double radius = 0.004;
  double foot_radius = 0.035;
  double foot_thickness = 0.004;
};

/// A cup: a frustum wall on a flat base, optionally a handle, a stem, or a long handle bar
/// (a spoon). Radii are outer radii (m).
struct CupParams {
  double bottom_radius = 0.04;
  double top_radius = 0.04;
  double height = 0.095;     ///< outer height of the cup from its base to the rim
  double wall = 0.004;
  double base = 0.006;       ///< bottom thickness
  bool has_handle = false;
  HandleParams handle;
  bool has_stem = false;
  StemParams stem;
  bool has_bar = false;      ///< a straight handle bar along +x at the rim (a spoon)
  double bar_length = 0.1;
  double bar_width = 0.012;
  double bar_thickness = 0.004;

  /// @return false and why if a dimension is not positive or the walls do not fit.
  bool IsValid(std::string* error) const;
};

/// Builds the geometry of a cup. @throws InputError naming `what` if the params are invalid.
ObjectGeometry BuildCup(const CupParams& params, const std::string& what = "shape",
                        const RevolveOptions& options = {});

}  // namespace sagat::physics
