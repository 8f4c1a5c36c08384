// Ice and water properties (MODEL.md §2, paper Table 1) and the closed-form
// ice mechanics of the paper's Section 2: characteristic length (Eq. 2),
// icebreaking radius (Eq. 1) and bending failure load (Eq. 10).
//
// Parameters are immutable after validation (STYLE.md 1); the mutable ice
// state is the IceEdge.
#pragma once

#include "levelice/ice/ice_conditions.hpp"

#include <string>

namespace levelice {

/// Water and gravity.  Defaults: MODEL.md §2 (viscosity is a Decision: the
/// paper gives neither it nor the water density explicitly).
struct WaterProperties {
  double density = 1025.0;                ///< rho_w, kg/m^3
  double kinematic_viscosity = 1.19e-6;   ///< nu_w, m^2/s
  double gravity = 9.81;                  ///< g, m/s^2

  /// Throws InputError naming `where` and the key ("water.density", ...).
  void validate(const std::string& where) const;
};

/// Level ice: material (paper Table 1), thickness, and the empirical
/// constants of the icebreaking model.  Keys in files: "ice.<name>".
struct IceProperties {
  double density = 880.0;               ///< rho_i, kg/m^3
  double youngs_modulus = 5.4e9;        ///< E, Pa
  double poisson_ratio = 0.33;          ///< nu, -
  double crushing_strength = 2.3e6;     ///< sigma_c, Pa (Eq. 5)
  double flexural_strength = 0.55e6;    ///< sigma_f, Pa (Eq. 10)
  double friction = 0.15;               ///< mu_i, hull-ice friction coefficient
  double thickness = 0.6;               ///< h_i, m

  double bending_cf = 3.1;              ///< Cf of Eq. 10 (paper's value)
  /// Cl > 0 and Cv < 0 of Eq. 1 are "tunable" in the paper and not given.
  /// Defaults come from the calibration documented in docs/CALIBRATION.md
  /// (MODEL.md §2 Decision); a scene may override them.
  double radius_cl = 0.25;              ///< Cl of Eq. 1, -
  double radius_cv = -0.1;              ///< Cv of Eq. 1, s/m
  /// Smallest opening angle used in Eq. 10 (MODEL.md §4.4 Decision), rad.
  double min_opening_angle = 0.5235987755982988;  // 30 deg
  /// Smallest icebreaking radius allowed when Cv*vn approaches -1, as a
  /// fraction of Cl*l: a fast impact cannot give a zero-size wedge.
  double min_radius_fraction = 0.2;
  /// Smallest depth of penetration at which a contact reaches the full ice
  /// thickness on the hull, m (MODEL.md section 12, decision 21).  Eq. 3-4
  /// reach it at Lc = h cot phi, which is zero on a vertical side: there
  /// any penetration, however small, gives the full-thickness area h Lh and
  /// the crushing force jumps from 0 to sigma_c h Lh (MN per metre) within
  /// a micrometre of sway.  Below this depth the area grows linearly with
  /// it instead; hull where h cot phi exceeds it is unaffected.  0 restores
  /// Eq. 3-4 as printed.
  double min_ramp_depth = 0.02;
  /// Sliding speed below which the friction of Eq. 6-7 grows in proportion
  /// to the speed instead of having its full magnitude mu_i Fcr, m/s
  /// (MODEL.md section 12, decision 24).  Coulomb friction's direction is
  /// undefined at zero sliding speed: with the full magnitude, a contact
  /// whose sliding velocity passes near zero (a creeping bow, a side at rest
  /// against the channel wall) switched mu_i Fcr, up to a meganewton, from
  /// one direction to the opposite between two iterations of Eq. 35, which
  /// then never converged.  0 restores the full magnitude at every nonzero
  /// speed.
  double friction_smoothing_speed = 0.01;
  /// How thickness, strengths and wedge radii vary (MODEL.md section 13);
  /// the default is uniform ice.  The values above are the means.
  IceVariability variability;

  /// Throws InputError naming `where` and the key ("ice.thickness", ...).
  void validate(const std::string& where) const;
};

/// Characteristic length of the floating ice plate (Eq. 2), m:
/// l = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4).
double characteristic_length(const IceProperties& ice, const WaterProperties& water);

/// Icebreaking radius (Eq. 1), m: R = Cl l (1 + Cv vn), vn the relative
/// normal velocity (m/s, positive into the ice).  Clamped below at
/// min_radius_fraction * Cl * l (documented extension; Eq. 1 reaches zero at
/// vn = -1/Cv).
double icebreaking_radius(const IceProperties& ice, double char_length, double vn);

/// Bending failure load of an ice wedge (Eq. 10), N:
/// Pf = Cf (theta/pi)^2 sigma_f h^2, theta the opening angle (rad), clamped
/// to [min_opening_angle, pi].
double bending_failure_load(const IceProperties& ice, double opening_angle);

}  // namespace levelice
