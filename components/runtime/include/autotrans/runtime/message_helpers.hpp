// Small constructors for contract building blocks (the generated classes have
// only setters).
#pragma once

#include "autotrans_reflect.hpp"

namespace autotrans::runtime {

inline msg::Vector3 vector3(double x, double y, double z) {
  msg::Vector3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

inline msg::Quaternion quaternion(double w, double x, double y, double z) {
  msg::Quaternion q;
  q.w(w);
  q.x(x);
  q.y(y);
  q.z(z);
  return q;
}

}  // namespace autotrans::runtime
