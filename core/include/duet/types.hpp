#pragma once
// Fixed-size Eigen types used across duet. Spatial 6-vectors are ordered [linear; angular], as the
// paper writes [v; ω] and [d_p; d_o]. Notation for frame-suffixed names: docs/notation.md.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace duet {

using Vector3d = Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix3d = Eigen::Matrix3d;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using VectorXd = Eigen::VectorXd;
using MatrixXd = Eigen::MatrixXd;
using Isometry3d = Eigen::Isometry3d;
using Quaterniond = Eigen::Quaterniond;

}  // namespace duet
