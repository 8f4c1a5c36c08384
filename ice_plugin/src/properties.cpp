// Ice and water properties: validation and the closed forms of Eq. 1, 2, 10.
#include "levelice/ice/properties.hpp"

#include "levelice/error.hpp"
#include "levelice/validation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace levelice {

void WaterProperties::validate(const std::string& where) const {
  require_positive(density, where, "water.density", "kg/m^3");
  require_positive(kinematic_viscosity, where, "water.kinematic_viscosity", "m^2/s");
  require_positive(gravity, where, "water.gravity", "m/s^2");
}

void IceProperties::validate(const std::string& where) const {
  require_positive(density, where, "ice.density", "kg/m^3");
  require_positive(youngs_modulus, where, "ice.youngs_modulus", "Pa");
  require_value(std::isfinite(poisson_ratio) && poisson_ratio > -1 && poisson_ratio < 0.5, poisson_ratio, where,
                "ice.poisson_ratio", "in (-1, 0.5)");
  require_positive(crushing_strength, where, "ice.crushing_strength", "Pa");
  require_positive(flexural_strength, where, "ice.flexural_strength", "Pa");
  require_in(friction, 0.0, 1.0, where, "ice.friction");
  require_positive(thickness, where, "ice.thickness", "m");
  require_value(thickness <= 20.0, thickness, where, "ice.thickness", "<= 20 m", "m");
  require_positive(bending_cf, where, "ice.bending_cf");
  require_positive(radius_cl, where, "ice.radius_cl");
  require_value(std::isfinite(radius_cv) && radius_cv <= 0, radius_cv, where, "ice.radius_cv",
                "<= 0 s/m (Eq. 1: faster impacts break smaller wedges)", "s/m");
  require_value(std::isfinite(min_opening_angle) && min_opening_angle > 0 && min_opening_angle <= std::numbers::pi,
                rad_to_deg(min_opening_angle), where, "ice.min_opening_angle_deg", "in (0, 180] deg", "deg");
  require_value(std::isfinite(min_radius_fraction) && min_radius_fraction > 0 && min_radius_fraction <= 1,
                min_radius_fraction, where, "ice.min_radius_fraction", "in (0, 1]");
  require_in(min_ramp_depth, 0, 1, where, "ice.min_ramp_depth", "m");
  require_in(friction_smoothing_speed, 0, 1, where, "ice.friction_smoothing_speed", "m/s");
  variability.validate(where);
}

double characteristic_length(const IceProperties& ice, const WaterProperties& water) {
  const double h = ice.thickness;
  const double nu = ice.poisson_ratio;
  return std::pow(ice.youngs_modulus * h * h * h /
                      (12.0 * (1.0 - nu * nu) * water.density * water.gravity),
                  0.25);
}

double icebreaking_radius(const IceProperties& ice, double char_length, double vn) {
  const double nominal = ice.radius_cl * char_length;
  return nominal * std::max(1.0 + ice.radius_cv * vn, ice.min_radius_fraction);
}

double bending_failure_load(const IceProperties& ice, double opening_angle) {
  const double theta = std::clamp(opening_angle, ice.min_opening_angle, std::numbers::pi);
  const double ratio = theta / std::numbers::pi;
  return ice.bending_cf * ratio * ratio * ice.flexural_strength * ice.thickness * ice.thickness;
}

}  // namespace levelice
