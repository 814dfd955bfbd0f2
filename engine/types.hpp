#pragma once
// Fixed-size Eigen types shared by the whole engine.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace psplab {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat63 = Eigen::Matrix<double, 6, 3>;

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace psplab
