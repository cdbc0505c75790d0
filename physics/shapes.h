#pragma once
/// @file
/// Procedural container families (cups, mugs, glasses, bowls, wine glasses, spoons), built as
/// revolved walls plus boxes (see physics/geometry.h). Object frame: origin at the centre of
/// the base, z up the axis, a handle along +x.

#include <string>

#include "sagat/physics/geometry.h"

namespace sagat::physics {

/// A handle of three bars: two arms leaving the wall at heights z_low and z_high and a grip
/// joining them `reach` outside the wall (m).
struct HandleParams {
  double reach = 0.03;
  double z_low = 0.02;
  double z_high = 0.075;
  double thickness = 0.01;  ///< bar cross-section in the x–z plane
  double width = 0.012;     ///< bar extent along y

  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("reach", self.reach);
    visit("z_low", self.z_low);
    visit("z_high", self.z_high);
    visit("thickness", self.thickness);
    visit("width", self.width);
  }
};

/// A stem and a foot below the cup (a wine glass).
struct StemParams {
  double height = 0.08;
  double radius = 0.004;
  double foot_radius = 0.035;
  double foot_thickness = 0.004;

  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("height", self.height);
    visit("radius", self.radius);
    visit("foot_radius", self.foot_radius);
    visit("foot_thickness", self.foot_thickness);
  }
};

/// A bottle's shoulder and neck above the body: a conical shoulder from the body's top radius
/// in to the neck, then a straight neck up to the mouth (outer radii, m; same wall thickness).
struct NeckParams {
  double shoulder = 0.03;  ///< height of the conical shoulder above the body's top
  double radius = 0.014;   ///< outer radius of the neck
  double height = 0.04;    ///< height of the straight neck above the shoulder

  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("shoulder", self.shoulder);
    visit("radius", self.radius);
    visit("height", self.height);
  }
};

/// A pitcher's spout: an open trough (a floor and two side walls) leaving the rim along −x,
/// opposite a handle. Its floor's top is level with the rim, so liquid poured over that side
/// of the rim runs out along it. The rim itself is not notched.
struct SpoutParams {
  double length = 0.03;       ///< how far the trough reaches outside the wall (m)
  double width = 0.03;        ///< inner width between the side walls (m)
  double thickness = 0.003;   ///< floor and side-wall thickness (m)
  double wall_height = 0.01;  ///< side-wall height above the floor's top (m)

  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("length", self.length);
    visit("width", self.width);
    visit("thickness", self.thickness);
    visit("wall_height", self.wall_height);
  }
};

/// A cup: a frustum wall on a flat base, optionally a handle, a stem, or a long handle bar
/// (a spoon), a bottle neck or a spout. Radii are outer radii (m).
struct CupParams {
  double bottom_radius = 0.04;
  double top_radius = 0.04;
  double height = 0.095;  ///< outer height of the cup from its base to the rim
  double wall = 0.004;
  double base = 0.006;  ///< bottom thickness
  bool has_handle = false;
  HandleParams handle;
  bool has_stem = false;
  StemParams stem;
  bool has_bar = false;  ///< a straight handle bar along +x at the rim (a spoon)
  double bar_length = 0.1;
  double bar_width = 0.012;
  double bar_thickness = 0.004;
  bool has_neck = false;  ///< a bottle: shoulder and neck above `height`
  NeckParams neck;
  bool has_spout = false;  ///< a pitcher's spout at the rim along −x
  SpoutParams spout;

  /// Height of the mouth (the rim, or the top of the neck) above the cup's base (m).
  double CalcRimHeight() const;

  /// @return false and why if a dimension is not positive or the walls do not fit.
  bool IsValid(std::string* error) const;

  /// The field list (common/fields.h); the YAML shape block has its own spelling (a part's
  /// block present sets its has_ flag), read in scenarios/object.cc.
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("bottom_radius", self.bottom_radius);
    visit("top_radius", self.top_radius);
    visit("height", self.height);
    visit("wall", self.wall);
    visit("base", self.base);
    visit("has_handle", self.has_handle);
    visit("handle", self.handle);
    visit("has_stem", self.has_stem);
    visit("stem", self.stem);
    visit("has_bar", self.has_bar);
    visit("bar_length", self.bar_length);
    visit("bar_width", self.bar_width);
    visit("bar_thickness", self.bar_thickness);
    visit("has_neck", self.has_neck);
    visit("neck", self.neck);
    visit("has_spout", self.has_spout);
    visit("spout", self.spout);
  }
};

/// Builds the geometry of a cup. @throws InputError naming `what` if the params are invalid.
ObjectGeometry BuildCup(const CupParams& params, const std::string& what = "shape",
                        const RevolveOptions& options = {});

}  // namespace sagat::physics
