#include "sagat/physics/shapes.h"

#include <cmath>
#include <sstream>

#include "sagat/common/error.h"

namespace sagat::physics {

bool CupParams::IsValid(std::string* error) const {
  std::ostringstream s;
  if (!(bottom_radius > 0) || !(top_radius > 0) || !(height > 0))
    s << "radii and height must be positive";
  else if (!(wall > 0) || !(base > 0))
    s << "wall and base thickness must be positive";
  else if (wall >= std::min(bottom_radius, top_radius))
    s << "wall (" << wall << ") must be thinner than the radius";
  else if (base >= height)
    s << "base (" << base << ") must be thinner than the height (" << height << ")";
  else if (has_handle && !(handle.reach > 0 && handle.z_high > handle.z_low &&
                           handle.thickness > 0 && handle.width > 0))
    s << "handle: need reach > 0, z_high > z_low, positive thickness and width";
  else if (has_handle && handle.z_high > height)
    s << "handle: z_high (" << handle.z_high << ") above the rim (" << height << ")";
  else if (has_stem && !(stem.height > 0 && stem.radius > 0 && stem.foot_radius > stem.radius &&
                         stem.foot_thickness > 0))
    s << "stem: need positive height, radius < foot_radius, positive foot thickness";
  else if (has_bar && !(bar_length > 0 && bar_width > 0 && bar_thickness > 0))
    s << "bar: dimensions must be positive";
  else if (has_neck && !(neck.shoulder > 0 && neck.height > 0 && neck.radius > wall &&
                         neck.radius < top_radius))
    s << "neck: need positive shoulder and height, wall (" << wall << ") < radius (" << neck.radius
      << ") < top_radius (" << top_radius << ")";
  else if (has_neck && (has_handle || has_bar || has_spout))
    s << "neck: a bottle has no handle, bar or spout";
  else if (has_spout && !(spout.length > 0 && spout.width > 0 && spout.thickness > 0 &&
                          spout.wall_height > 0 && spout.width < 1.5 * top_radius))
    s << "spout: need positive dimensions and width (" << spout.width << ") below 1.5 top_radius";
  if (error) *error = s.str();
  return s.str().empty();
}

double CupParams::CalcRimHeight() const {
  return height + (has_neck ? neck.shoulder + neck.height : 0.0);
}

ObjectGeometry BuildCup(const CupParams& p, const std::string& what,
                        const RevolveOptions& options) {
  std::string error;
  if (!p.IsValid(&error)) ThrowInputError(what, "shape", error);
  const double z0 = p.has_stem ? p.stem.height : 0.0;  // height of the cup's base
  std::vector<WallSegment> walls;
  std::vector<BoxPiece> boxes;
  // wall mid-line; the slant widens the horizontal wall thickness by 1 / cos(α)
  const double slant = std::atan2(p.top_radius - p.bottom_radius, p.height);
  const double half_horizontal = 0.5 * p.wall / std::cos(slant);
  // the wall stands on the base, so that only the base's few wedges touch the table
  const Eigen::Vector2d wall_a(p.bottom_radius - half_horizontal - 0.5 * p.base * std::tan(slant),
                               z0 + 0.5 * p.base);
  const Eigen::Vector2d wall_b(p.top_radius - half_horizontal, z0 + p.height);
  walls.push_back({wall_a, wall_b, p.wall});
  // base disc, reaching under the wall
  walls.push_back({Eigen::Vector2d(0, z0 + 0.5 * p.base),
                   Eigen::Vector2d(p.bottom_radius - 0.5 * half_horizontal, z0 + 0.5 * p.base),
                   p.base});
  if (p.has_stem) {
    walls.push_back({Eigen::Vector2d(0, 0.5 * p.stem.foot_thickness),
                     Eigen::Vector2d(p.stem.foot_radius, 0.5 * p.stem.foot_thickness),
                     p.stem.foot_thickness});
    // the stem as a thin disc-stack is poor; a square bar of the same area is enough
    BoxPiece stem;
    const double half = 0.5 * std::sqrt(M_PI) * p.stem.radius;
    stem.X_OB.translation() = Eigen::Vector3d(0, 0, 0.5 * (p.stem.height + p.stem.foot_thickness));
    stem.half_extents =
        Eigen::Vector3d(half, half, 0.5 * (p.stem.height - p.stem.foot_thickness) + 0.001);
    boxes.push_back(stem);
  }
  auto outer_radius_at = [&](double z) {
    return p.bottom_radius + (p.top_radius - p.bottom_radius) * (z - z0) / p.height;
  };
  if (p.has_handle) {
    const HandleParams& h = p.handle;
    const double t = h.thickness;
    for (const double z : {z0 + h.z_low, z0 + h.z_high}) {
      // an arm from inside the wall to the grip
      const double r_wall = outer_radius_at(z) - 0.5 * p.wall;
      const double x_grip = outer_radius_at(z) + h.reach;
      BoxPiece arm;
      arm.X_OB.translation() = Eigen::Vector3d(0.5 * (r_wall + x_grip), 0, z);
      arm.half_extents = Eigen::Vector3d(0.5 * (x_grip - r_wall), 0.5 * h.width, 0.5 * t);
      boxes.push_back(arm);
    }
    const double x_grip =
        0.5 * (outer_radius_at(z0 + h.z_low) + outer_radius_at(z0 + h.z_high)) + h.reach;
    BoxPiece grip;
    grip.X_OB.translation() = Eigen::Vector3d(x_grip, 0, z0 + 0.5 * (h.z_low + h.z_high));
    grip.half_extents = Eigen::Vector3d(0.5 * t, 0.5 * h.width, 0.5 * (h.z_high - h.z_low + t));
    boxes.push_back(grip);
  }
  if (p.has_bar) {
    const double z = z0 + p.height - 0.5 * p.bar_thickness;
    const double r = p.top_radius - 0.5 * p.wall;
    BoxPiece bar;
    bar.X_OB.translation() = Eigen::Vector3d(r + 0.5 * p.bar_length, 0, z);
    bar.half_extents =
        Eigen::Vector3d(0.5 * p.bar_length, 0.5 * p.bar_width, 0.5 * p.bar_thickness);
    boxes.push_back(bar);
  }
  if (p.has_spout) {
    // a trough along −x: floor top level with the rim, side walls on it
    const SpoutParams& s = p.spout;
    const double r_in = p.top_radius - 2 * half_horizontal;  // from inside the wall
    const double x_end = p.top_radius + s.length;
    const double z_top = z0 + p.height;
    BoxPiece floor;
    floor.X_OB.translation() = Eigen::Vector3d(-0.5 * (r_in + x_end), 0, z_top - 0.5 * s.thickness);
    floor.half_extents =
        Eigen::Vector3d(0.5 * (x_end - r_in), 0.5 * s.width + s.thickness, 0.5 * s.thickness);
    boxes.push_back(floor);
    for (const double side : {1.0, -1.0}) {
      BoxPiece wall;
      wall.X_OB.translation() = Eigen::Vector3d(
          -0.5 * (r_in + x_end), side * 0.5 * (s.width + s.thickness), z_top + 0.5 * s.wall_height);
      wall.half_extents =
          Eigen::Vector3d(0.5 * (x_end - r_in), 0.5 * s.thickness, 0.5 * s.wall_height);
      boxes.push_back(wall);
    }
  }
  // cavity: from the top of the base to the rim, inside the wall
  std::vector<double> cavity_z = {z0 + p.base, z0 + p.height};
  std::vector<double> cavity_r;
  for (const double z : cavity_z) cavity_r.push_back(outer_radius_at(z) - 2 * half_horizontal);
  if (p.has_neck) {
    // shoulder mid-line from the body's top in to the neck, then the neck straight up
    const NeckParams& n = p.neck;
    const Eigen::Vector2d shoulder_a = wall_b;
    const Eigen::Vector2d shoulder_b(n.radius - 0.5 * p.wall, z0 + p.height + n.shoulder);
    const Eigen::Vector2d neck_b(n.radius - 0.5 * p.wall, z0 + p.height + n.shoulder + n.height);
    walls.push_back({shoulder_a, shoulder_b, p.wall});
    walls.push_back({shoulder_b, neck_b, p.wall});
    // the cavity follows the shoulder's inner surface: the mid-line moved half a wall inwards
    // (towards the axis and down), entered a wall below the body's top so that it stays inside
    const Eigen::Vector2d u = (shoulder_b - shoulder_a).normalized();
    const Eigen::Vector2d inward(-u.y(), u.x());  // u = (−cos φ, sin φ) → (−sin φ, −cos φ)
    const double r_neck_in = n.radius - p.wall;
    const Eigen::Vector2d a_in = shoulder_a + 0.5 * p.wall * inward;
    // where the inner line reaches the neck's inner radius
    const double t = (a_in.x() - r_neck_in) / -u.x();
    const double z_neck_in = a_in.y() + t * u.y();
    cavity_z.back() = z0 + p.height - p.wall;
    cavity_r.back() = outer_radius_at(cavity_z.back()) - 2 * half_horizontal;
    cavity_z.push_back(std::min(z_neck_in, neck_b.y()));
    cavity_r.push_back(r_neck_in);
    cavity_z.push_back(neck_b.y());
    cavity_r.push_back(r_neck_in);
  }
  return BuildRevolvedObject(walls, boxes, cavity_z, cavity_r, options);
}

}  // namespace sagat::physics
