// Small fixed-size vectors and matrices; the dimension D is a template parameter
// so a 2D scene stores and computes two components, never a third.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>  // inverse() of small fixed-size matrices

namespace slurry {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;
template <int D>
using Mat = Eigen::Matrix<double, D, D>;

}  // namespace slurry
