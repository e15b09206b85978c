#pragma once
// Objects shared by the dynamics tests, fixed here so that the tests pin the
// dynamics and not the built-in object models (docs/objects.md may revise
// those).
#include <string>

#include <Eigen/Geometry>

#include "graspx/geometry/shape.h"
#include "graspx/objects/object.h"

namespace graspx::test {

/// A 1 kg cardboard box of size_x x size_y x size_z (m) standing on the table:
/// the origin of O at the centre of its footprint, z up.
inline objects::Object StandingCardboardBox(const std::string& name, double size_x, double size_y,
                                            double size_z) {
  objects::Object::Spec spec;
  spec.name = name;
  spec.model = "primitive";
  spec.mass = 1.0;
  spec.material = "cardboard";
  return objects::Object::FromPrimitives(
      {geometry::Box(size_x, size_y, size_z,
                     Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.5 * size_z)))},
      spec);
}

}  // namespace graspx::test
