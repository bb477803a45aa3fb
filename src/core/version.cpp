#include "stsp/core/version.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <boost/version.hpp>
#include <ceres/version.h>
#include <sundials/sundials_config.h>

namespace stsp {

std::string version() { return STSP_VERSION; }

std::string library_versions() {
  return fmt::format(
      "SUNDIALS (CVODES) {}\nCeres Solver {}\nEigen {}.{}.{}\nBoost {}.{}.{}\n"
      "ODE (Open Dynamics Engine) {}\n",
      SUNDIALS_VERSION, CERES_VERSION_STRING, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
      EIGEN_MINOR_VERSION, BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100,
      STSP_ODE_VERSION);
}

}  // namespace stsp
