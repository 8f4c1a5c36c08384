#include "levelice/engine/recorder.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <iterator>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>

namespace levelice {
namespace {

// The bytes of std::to_chars(p, ..., v) (the shortest round trip; end - p
// >= 32), faster
// for the whole numbers below 1e5 that many columns hold (counts, flags,
// zeros): their shortest form is the integer's digits (with n <= 5 digits
// the exponent form, at least 5 characters, never is shorter).  A signed
// zero keeps its sign ("-0").
char* put_number(char* p, char* end, double v) {
  if (v == 0) {
    if (std::signbit(v)) *p++ = '-';
    *p++ = '0';
    return p;
  }
  if (std::abs(v) < 1e5) {
    const long i = static_cast<long>(v);
    if (static_cast<double>(i) == v) return std::to_chars(p, end, i).ptr;
  }
  return write_number(p, v);   // std::to_chars's bytes (validation.hpp)
}

}  // namespace

TimeSeriesWriter::TimeSeriesWriter(std::ostream& out) : out_(out) {}

std::vector<std::string> TimeSeriesWriter::columns() {
  return {"t[s]", "x[m]", "y[m]", "psi[rad]", "u[m/s]", "v[m/s]", "r[rad/s]",
          "u_dot[m/s2]", "v_dot[m/s2]", "r_dot[rad/s2]",
          "F1_brk[N]", "F2_brk[N]", "F6_brk[N m]",
          "F1_disp[N]", "F2_disp[N]",
          "F1_ice[N]", "F2_ice[N]", "F6_ice[N m]",
          "F1_prop[N]", "F1_rud[N]", "F2_rud[N]", "F6_rud[N m]",
          "F2_cross[N]", "F6_cross[N m]",
          "F1_cor[N]", "F2_cor[N]", "F6_cor[N m]",
          "F1_tot[N]", "F2_tot[N]", "F6_tot[N m]", "F1_ittc[N]",
          "rudder[rad]", "propulsion[-]", "rudder_flow[m/s]",
          "iterations[-]", "converged[-]", "breaks[-]", "contact_nodes[-]", "zones[-]",
          "contact_area[m2]", "F1_ext[N]", "F2_ext[N]", "F6_ext[N m]",
          "F1_hull[N]", "F2_hull[N]", "F6_hull[N m]"};
}

void TimeSeriesWriter::header() {
  const auto c = columns();
  for (std::size_t i = 0; i < c.size(); ++i) out_ << (i ? "," : "") << c[i];
  out_ << '\n';
}

void TimeSeriesWriter::values(const ShipSimulation& sim, double* out) {
  const KinematicState& s = sim.state();
  const ForceBuffers& f = sim.forces();
  const Vec3 ice = f.ice();
  const IceEvaluation& e = sim.ice_evaluation();
  const double vals[kColumns] = {sim.time(), s.eta.x, s.eta.y, s.eta.psi, s.nu(0), s.nu(1), s.nu(2),
                         s.nu_dot(0), s.nu_dot(1), s.nu_dot(2),
                         f.ice_breaking(0), f.ice_breaking(1), f.ice_breaking(2),
                         f.ice_displacing(0), f.ice_displacing(1),
                         ice(0), ice(1), ice(2),
                         f.propeller(0), f.rudder(0), f.rudder(1), f.rudder(2),
                         f.crossflow(1), f.crossflow(2),
                         f.coriolis(0), f.coriolis(1), f.coriolis(2),
                         f.total(0), f.total(1), f.total(2), f.ittc_surge,
                         sim.controls().rudder, sim.controls().propulsion, f.rudder_flow_speed,
                         static_cast<double>(sim.last_step().iterations),
                         sim.last_step().converged ? 1.0 : 0.0,
                         static_cast<double>(sim.last_step().breaks),
                         static_cast<double>(e.contacts.nodes_in_contact()),
                         static_cast<double>(e.contacts.zones.size()), e.loads.area,
                         f.external(0), f.external(1), f.external(2),
                         f.hull(0), f.hull(1), f.hull(2)};
  std::copy(std::begin(vals), std::end(vals), out);
}

void TimeSeriesWriter::row(const ShipSimulation& sim) {
  double vals[kColumns];
  values(sim, vals);
  // format_number's digits, written straight into the line's buffer (32
  // bytes a number and its comma suffice; sized once)
  constexpr std::size_t kRoom = 33;
  if (line_.size() < kRoom * std::size(vals) + 1) line_.resize(kRoom * std::size(vals) + 1);
  char* const begin = line_.data();
  char* p = begin;
  for (std::size_t i = 0; i < std::size(vals); ++i) {
    if (i) *p++ = ',';
    p = put_number(p, p + 32, vals[i]);
  }
  *p++ = '\n';
  out_.write(begin, p - begin);
}

void BatchMeans::add(double x) {
  block_sum_ += x;
  if (++in_block_ < block_) return;
  const double m = block_sum_ / static_cast<double>(block_);
  sum_ += m;
  sum_sq_ += m * m;
  ++blocks_;
  block_sum_ = 0;
  in_block_ = 0;
}

double BatchMeans::standard_error() const {
  if (blocks_ < 4) return std::numeric_limits<double>::quiet_NaN();
  const double k = static_cast<double>(blocks_), mean = sum_ / k;
  return std::sqrt(std::max(0.0, (sum_sq_ - k * mean * mean) / (k - 1)) / k);
}

void SteadyAccumulator::add(const ShipSimulation& sim) {
  const double t = sim.time();
  if (t < start_ - 1e-9) return;
  const KinematicState& st = sim.state();
  const ForceBuffers& f = sim.forces();
  if (first_) {
    s_.window_start = t;
    psi0_ = st.eta.psi;
    x0_ = st.eta.x;
    y0_ = st.eta.y;
    first_ = false;
    ice_batches_ = BatchMeans(std::lround(SteadyStatistics::kBatchSeconds / sim.dt()));
    stem_last_E_ = st.eta.to_earth({sim.hull().x_max(), 0.0});
    track_since_sample_ = SteadyStatistics::kIceMetSpacing;   // the first sample at the window's start
  }
  sample_ice_met(sim);
  s_.window_end = t;
  psi1_ = st.eta.psi;
  ++s_.samples;
  const double ice = -f.ice()(0);
  s_.ice_resistance += ice;
  sum_sq_ice_ += ice * ice;
  ice_batches_.add(ice);
  s_.breaking_resistance += -f.ice_breaking(0);
  s_.displacing_resistance += -f.ice_displacing(0);
  s_.surge_speed += st.nu(0);
  s_.sway_speed += st.nu(1);
  s_.yaw_rate += st.nu(2);
  s_.net_thrust += f.propeller(0);
  s_.total_surge_force += f.total(0);
  s_.ice_sway_force += f.ice()(1);
  s_.ice_yaw_moment += f.ice()(2);
  {
    // -F1brk by hull region: the loads of the evaluation behind forces()
    const Hull& hull = sim.hull();
    const double x_max = hull.x_max(), length = hull.x_max() - hull.x_min();
    for (const ZoneLoad& z : sim.ice_evaluation().loads.zones)
      for (const SegmentLoad& sl : z.segments) {
        const double aft = (x_max - sl.point_B.x()) / length;
        std::size_t k = 0;
        while (k < SteadyStatistics::kRegionBounds.size() && aft >= SteadyStatistics::kRegionBounds[k]) ++k;
        s_.breaking_by_region[k] += -sl.force_B.x();
        s_.breaking_yaw_by_region[k] += sl.point_B.x() * sl.force_B.y() - sl.point_B.y() * sl.force_B.x();
      }
  }
  s_.rudder_yaw_moment += f.rudder(2);
  s_.hull_water_yaw_moment += f.crossflow(2) + f.hull(2);
  s_.coriolis_yaw_moment += f.coriolis(2);
  const double x = st.eta.x - x0_, y = st.eta.y - y0_, z = x * x + y * y;
  sx_ += x; sy_ += y; sxx_ += x * x; syy_ += y * y; sxy_ += x * y;
  sxz_ += x * z; syz_ += y * z; sz_ += z;
}

void SteadyAccumulator::sample_ice_met(const ShipSimulation& sim) {
  const IceSheet* sheet = sim.ice();
  if (!sheet || sheet->model().conditions.uniform()) return;
  const Hull& hull = sim.hull();
  const Pose2& eta = sim.state().eta;
  const Vec2 stem_E = eta.to_earth({hull.x_max(), 0.0});
  track_since_sample_ += (stem_E - stem_last_E_).norm();
  stem_last_E_ = stem_E;
  if (track_since_sample_ < SteadyStatistics::kIceMetSpacing - 1e-9) return;
  track_since_sample_ = 0;
  const IceConditions& c = sheet->model().conditions;
  constexpr int n = SteadyStatistics::kIceMetPoints;
  for (int k = 0; k < n; ++k) {
    // evenly across the beam: the middles of n equal strips
    const double y_B = (-0.5 + (k + 0.5) / n) * hull.max_beam();
    const LocalIce l = c.at(eta.to_earth({hull.x_max(), y_B}));
    ice_met_sum_[0] += l.thickness;
    ice_met_sum_[1] += l.flexural_strength;
    ice_met_sum_[2] += l.crushing_strength;
  }
  ++s_.ice_met_samples;
}

SteadyStatistics SteadyAccumulator::result() const {
  SteadyStatistics r = s_;
  if (r.samples == 0) return r;
  const double n = static_cast<double>(r.samples);
  for (double* v : {&r.ice_resistance, &r.breaking_resistance, &r.displacing_resistance,
                    &r.surge_speed, &r.sway_speed, &r.yaw_rate, &r.net_thrust,
                    &r.total_surge_force, &r.ice_sway_force, &r.ice_yaw_moment, &r.rudder_yaw_moment,
                    &r.hull_water_yaw_moment, &r.coriolis_yaw_moment})
    *v /= n;
  for (double& v : r.breaking_by_region) v /= n;
  for (double& v : r.breaking_yaw_by_region) v /= n;
  if (r.ice_met_samples > 0)
    for (std::size_t k = 0; k < 3; ++k)
      r.ice_met[k] = ice_met_sum_[k] / static_cast<double>(r.ice_met_samples * SteadyStatistics::kIceMetPoints);
  r.ice_resistance_std = std::sqrt(std::max(0.0, sum_sq_ice_ / n - r.ice_resistance * r.ice_resistance));
  r.batches = ice_batches_.blocks();
  r.ice_resistance_sem = ice_batches_.standard_error();
  r.heading_change = psi1_ - psi0_;
  r.turning_diameter = std::numeric_limits<double>::quiet_NaN();
  if (std::abs(r.heading_change) >= 0.5 * std::numbers::pi) {
    // Kasa fit: x^2 + y^2 + D x + E y + F = 0 in least squares
    Eigen::Matrix3d A;
    A << sxx_, sxy_, sx_, sxy_, syy_, sy_, sx_, sy_, n;
    const Eigen::Vector3d b(-sxz_, -syz_, -sz_);
    const Eigen::Vector3d p = A.ldlt().solve(b);
    const double rad2 = 0.25 * (p(0) * p(0) + p(1) * p(1)) - p(2);
    if (rad2 > 0) r.turning_diameter = 2 * std::sqrt(rad2);
  }
  return r;
}

}  // namespace levelice
