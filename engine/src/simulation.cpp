// The Newmark iteration with bending failures located inside the step.
// See the design note in simulation.hpp.
#include "levelice/engine/simulation.hpp"

#include "levelice/engine/break_location.hpp"
#include "levelice/validation.hpp"

#include "levelice/ice/lindqvist.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <iterator>
#include <sstream>
#include <utility>

namespace levelice {
namespace {

using Clock = std::chrono::steady_clock;

// Stage clock: lap() adds the time since the last lap to `acc` (when on).
struct StageClock {
  bool on;
  Clock::time_point t;
  explicit StageClock(bool enabled) : on(enabled), t(enabled ? Clock::now() : Clock::time_point{}) {}
  void lap(double& acc) {
    if (!on) return;
    const Clock::time_point now = Clock::now();
    acc += std::chrono::duration<double>(now - t).count();
    t = now;
  }
  void restart() { if (on) t = Clock::now(); }
};

double ratio_of(const IceEvaluation& e) { return e.loads.max_break_ratio(); }

}  // namespace

ShipSimulation::ShipSimulation(const Scenario& scenario) : scenario_(scenario) {
  scenario_.validate();
  const ShipModel& ship = scenario_.ship;
  mass_ = ship.mass.total();
  mass_inv_ = mass_.inverse();
  ctx_.ship = &scenario_.ship;
  ctx_.hull = &*scenario_.ship.hull;
  ctx_.water = &scenario_.water;
  ctx_.coriolis = scenario_.stepper.coriolis;
  ctx_.mmg = scenario_.hydrodynamics.model == HydrodynamicsSpec::Model::mmg;

  const InitialState& in = scenario_.initial;
  state_.eta = Pose2{in.x, in.y, in.heading};
  if (scenario_.motion.mode == MotionSpec::Mode::towed) {
    towed_heading_ = in.heading;
    state_.nu = Vec3(scenario_.motion.towed_speed, 0, 0);
  } else {
    state_.nu = Vec3(in.u, in.v, in.r);
  }

  // the level ice: a straight edge edge_distance ahead of the stem (MODEL.md §3)
  // (MODEL.md section 13: a seeded offset of the edge, and the realisation
  // of the varying ice, both drawn from run.seed)
  const IceSheetSpec& sh = scenario_.sheet;
  const auto seed = static_cast<std::uint64_t>(scenario_.run.seed);
  const double offset = sh.edge_offset_range > 0 ? sh.edge_offset_range * unit_open(mix64(mix64(seed) ^ 0x5eedULL)) : 0.0;
  if (!sh.open_water) {
    const Vec2 dir(std::cos(in.heading), std::sin(in.heading));
    const Vec2 point = state_.eta.to_earth({hull().x_max(), 0.0}) + (sh.edge_distance + offset) * dir;
    ice_.emplace(IceSheet::straight(IceModel::make(scenario_.ice, scenario_.water, seed), point,
                                    in.heading, sh.edge_angle, sh.half_width, sh.node_spacing));
    ctx_.ice = &*ice_;
    ctx_.edge_point = point;
    ctx_.edge_normal = Vec2(std::cos(in.heading + sh.edge_angle), std::sin(in.heading + sh.edge_angle));
    ctx_.submersion_resistance =
        lindqvist(lindqvist_hull(ship), scenario_.ice, scenario_.water, 0.0).submersion;
    ice_->prepare(hull(), state_.eta, 2.0);
  }
  // with a steering-gear rate the rudder starts at its command before any
  // step (a rudder step at t = 0 is then ramped, as the gear would)
  const double t_start = std::isfinite(ship.rudder.max_rate) ? -std::numeric_limits<double>::infinity() : 0.0;
  controls_ = override_ ? *override_
                        : controls_at(scenario_.controls, ship.rudder.max_angle, t_start, state_);
  reevaluate(state_);
  check_finite(state_, forces_);
}

StepProfile ShipSimulation::profile() const {
  StepProfile p = profile_;
  if (ice_) p.ice = ice_->profile();
  return p;
}

void ShipSimulation::set_timing(bool on) {
  timing_ = on;
  if (ice_) ice_->set_timing(on);
}

void ShipSimulation::reevaluate(KinematicState& s) {
  ++profile_.evaluations;
  forces_ = assemble_forces(ctx_, s, controls_, &eval_);
  if (scenario_.motion.mode == MotionSpec::Mode::towed) s.nu_dot = Vec3::Zero();
  else s.nu_dot = mass_inv_ * forces_.total;
}

void ShipSimulation::advance(const KinematicState& s, const ControlState& c, double h,
                             Advance& a, const Vec3* predictor, Until until) const {
  a.iterations = 0;
  a.converged = true;
  a.stopped = false;
  a.residual = 0;
  if (scenario_.motion.mode == MotionSpec::Mode::towed) {
    // prescribed motion: constant speed along the initial heading
    a.state = s;
    const double u = scenario_.motion.towed_speed;
    a.state.eta.x += u * h * std::cos(towed_heading_);
    a.state.eta.y += u * h * std::sin(towed_heading_);
    a.state.eta.psi = towed_heading_;
    a.state.nu = Vec3(u, 0, 0);
    a.state.nu_dot = Vec3::Zero();
    a.forces = assemble_forces(ctx_, a.state, c, &a.eval);
    ++profile_.evaluations;
    a.iterations = 1;
    return;
  }
  const double length = scenario_.ship.dims.lpp;
  const StepperOptions& opt = scenario_.stepper;
  // the iteration of the step (newmark.hpp, iterate_force): the first trial
  // with the predictor nu_dot(k+1) = nu_dot(k), the others with M^-1 x
  const Vec3& a0 = predictor ? *predictor : s.nu_dot;
  const ForceIteration it = iterate_force(
      mass_ * a0, length, opt.tolerance, opt.max_iterations,
      [&](const Vec3& x, int i) {
        const KinematicState trial = newmark_advance(s, i == 0 ? a0 : Vec3(mass_inv_ * x), h);
        a.forces = assemble_forces(ctx_, trial, c, &a.eval);
        ++profile_.evaluations;
        return a.forces.total;
      },
      [&](int) {
        return until == Until::evaluated || (until == Until::failure && ratio_of(a.eval) >= 1.0);
      });
  a.iterations = it.iterations;
  a.converged = it.converged;
  a.stopped = it.stopped;
  a.residual = it.residual;
  const Vec3 acc = mass_inv_ * it.force;
  a.state = newmark_advance(s, acc, h);
}

ControlState ShipSimulation::checked_controls(ControlState c) const {
  require_value(std::isfinite(c.propulsion) && c.propulsion >= 0 && c.propulsion <= 1, c.propulsion, "set_controls",
                "propulsion", "in [0, 1] (a fraction of full power)");
  require_finite(c.rudder, "set_controls", "rudder", "rad");
  const double limit = scenario_.ship.rudder.max_angle;
  c.rudder = std::clamp(c.rudder, -limit, limit);
  return c;
}

void ShipSimulation::step() {
  StageClock total(timing_);
  const double t0 = time(), dt = scenario_.stepper.dt;
  hold_controls(t0);                  // controls(t), held over the step
  prepare_ice();                      // refine the edge near the hull
  StepStats st;
  last_breaks_.clear();
  KinematicState s = state_;
  double done = 0;                    // of the step, s
  while (done < dt) {                 // once, unless a failure is located inside the step
    double taken = 0;
    Advance& a = advance_to_failure(s, dt - done, st, taken);   // Newmark iteration; the first FV = Pf
    const CommitStats cs = commit_ice(a, t0 + done + taken, st);  // wedges break, crushed ice clears
    accept(a, cs, s);                 // the state, forces and loads after the commit
    done += taken;
    if (dt - done < 1e-9 * dt) break;
  }
  finish_step(s, st);                 // far ice, counters, finite check, profile
  total.lap(profile_.step_s);
}

void ShipSimulation::hold_controls(double t) {
  const ControlSpec& spec = scenario_.controls;
  const RudderParams& rudder = scenario_.ship.rudder;
  ControlState c = override_ ? *override_ : controls_at(spec, rudder.max_angle, t, state_);
  if (!override_ && spec.zigzag_heading > 0 && t >= spec.rudder_step_time)
    c.rudder = zigzag_.rudder(spec, state_.eta.psi);
  // the steering gear follows the command at its rate (from the angle held
  // over the last step)
  c.rudder = steer(controls_.rudder, c.rudder, rudder.max_rate, scenario_.stepper.dt);
  controls_ = c;
}

void ShipSimulation::prepare_ice() {
  if (!ice_) return;   // open water
  // refine well ahead of the hull: a step moves it by far less than 2 m
  const double margin = 2.0 + 2.0 * scenario_.stepper.dt * state_.nu.head<2>().norm();
  counters_.refined_nodes += static_cast<long>(ice_->prepare(hull(), state_.eta, margin));
}

ShipSimulation::Advance& ShipSimulation::advance_to_failure(const KinematicState& s, double h, StepStats& st,
                                                            double& taken) {
  StageClock clock(timing_);
  const StepperOptions& opt = scenario_.stepper;
  const double start_ratio = ratio_of(eval_);   // FV/Pf at s, after the last commit
  // a failure inside (0, h] is located (MODEL.md decision 14): the whole
  // step is then iterated only until an evaluation shows it (its end is
  // the bracket's upper end, and committed only if no sub-step replaces it)
  const bool may_locate = opt.locate_breaks && start_ratio < 1.0 && st.located_breaks < 4;
  Advance* a = &adv_a_;
  advance(s, controls_, h, *a, nullptr, may_locate ? Until::failure : Until::converged);
  st.iterations += a->iterations;
  taken = h;
  if (may_locate && ratio_of(a->eval) >= 1.0) {
    // a zone failed within (0, h]: commit at the first failure, not at the end (break_location.hpp)
    FailureBracket bracket{0, h, start_ratio - 1, ratio_of(a->eval) - 1};
    Advance* b = &adv_b_;
    // each sub-step's trial: nu_dot(k+1) interpolated between the step's
    // start and its end (M^-1 of the whole step's last force), one
    // evaluation (its g is all the search uses)
    const Vec3 a_start = s.nu_dot, a_end = a->state.nu_dot;
    taken = locate_failure(
        bracket, 1e-3 * opt.dt, 8,
        [&](double f) {
          const Vec3 pred = a_start + (f / h) * (a_end - a_start);
          advance(s, controls_, f, *b, &pred, Until::evaluated);
          st.iterations += b->iterations;
          return ratio_of(b->eval) - 1;
        },
        [&] { std::swap(a, b); }, opt.break_tolerance);
    ++st.located_breaks;
  }
  if (a->stopped) {
    // the advance to commit, iterated to Eq. 35 from the force its
    // evaluation gave (M^-1 tau as the predictor: the plain iteration's next trial)
    const Vec3 pred = a->state.nu_dot;
    advance(s, controls_, taken, *a, &pred);
    st.iterations += a->iterations;
  }
  st.converged = st.converged && a->converged;
  st.residual = a->residual;
  clock.lap(profile_.iterate_s);
  return *a;
}

CommitStats ShipSimulation::commit_ice(Advance& a, double t, StepStats& st) {
  if (!ice_) return {};   // open water
  const CommitStats cs = ice_->commit(hull(), a.eval, a.state.eta, a.state.twist(), t);
  st.breaks += cs.breaks;
  st.cleared += cs.cleared_nodes;
  // the commit's break events become this step's (the sheet's queue stays empty)
  if (!ice_->pending_breaks().empty()) {
    std::vector<BreakEvent> b = ice_->take_breaks();
    last_breaks_.insert(last_breaks_.end(), std::make_move_iterator(b.begin()), std::make_move_iterator(b.end()));
  }
  counters_.far_conflicts += static_cast<long>(cs.far_conflicts);
  return cs;
}

void ShipSimulation::accept(Advance& a, const CommitStats& cs, KinematicState& s) {
  s = a.state;
  forces_ = a.forces;
  std::swap(eval_, a.eval);   // (a.eval's buffers serve the next advance)
  if (cs.breaks > 0 || cs.cleared_nodes > 0) {
    // the edge changed under the ship: nu_dot at s from the new edge, for the next step's predictor
    StageClock clock(timing_);
    reevaluate(s);
    clock.lap(profile_.reevaluate_s);
  }
}

void ShipSimulation::finish_step(const KinematicState& s, const StepStats& st) {
  state_ = s;
  ++counters_.steps;
  // ice far behind, kept with less detail every 10 s (IceSheetSpec)
  const IceSheetSpec& sheet = scenario_.sheet;
  if (ice_ && sheet.forget_distance > 0) {
    const long every = std::max(1L, std::lround(10.0 / scenario_.stepper.dt));
    if (counters_.steps % every == 0)
      ice_->forget_far(hull(), state_.eta.position(), sheet.forget_distance, sheet.forget_tolerance);
  }
  counters_.iterations += st.iterations;
  if (!st.converged) ++counters_.nonconverged_steps;
  counters_.breaks += static_cast<long>(st.breaks);
  counters_.located_breaks += st.located_breaks;
  last_ = st;
  check_finite(state_, forces_);
  ++profile_.steps;
  profile_.contact_nodes += static_cast<long>(eval_.contacts.nodes_in_contact());
  profile_.zones += static_cast<long>(eval_.contacts.zones.size());
}

void ShipSimulation::check_finite(const KinematicState& s, const ForceBuffers& f) const {
  auto fail = [&](const char* what) {
    std::ostringstream m;
    m << "numerical trouble at step " << counters_.steps << " (t = " << time() << " s): " << what
      << " is not finite";
    throw NumericalError(m.str());
  };
  if (!std::isfinite(s.eta.x) || !std::isfinite(s.eta.y) || !std::isfinite(s.eta.psi)) fail("the pose");
  if (!s.nu.allFinite()) fail("the velocity");
  if (!s.nu_dot.allFinite()) fail("the acceleration");
  if (!f.ice_breaking.allFinite()) fail("the icebreaking force");
  if (!f.ice_displacing.allFinite()) fail("the ice displacing force");
  if (!f.propeller.allFinite()) fail("the propeller force");
  if (!f.rudder.allFinite()) fail("the rudder force");
  if (!f.crossflow.allFinite()) fail("the cross-flow force");
  if (!f.hull.allFinite()) fail("the MMG hull force");
  if (!f.coriolis.allFinite()) fail("the Coriolis force");
}

}  // namespace levelice
