// The ship in ice, stepped by the paper's Newmark iteration (MODEL.md §8).
// Bullet-free: the Bullet adapters (bullet_world.hpp) call step() from a
// btActionInterface, so the standalone and the attached ways of running go
// through this one code path.
//
// Design note -- one step (DESIGN.md), ShipSimulation::step() line by line:
//   hold_controls(t)        the autopilot or the override, held over the step
//   prepare_ice()           refine the edge near the hull (IceSheet::prepare)
//   repeat, once unless a failure is located inside the step:
//     advance_to_failure    advance(): predict nu_dot(k+1) = nu_dot(k), then
//                             repeat (the paper's iteration, Eq. 35)
//                               trial state (Eq. 29-30) -> contacts, loads,
//                               all forces -> tau; nu_dot = (M + A)^-1 tau
//                             until |tau(i) - tau(i-1)| / |tau(i)| < eps
//                             (norm of F1, F2, F6/Lpp);
//                           if some zone's FV >= Pf at the end and not at the
//                           start (MODEL.md §8, §10.2; the iteration stops at
//                           the first evaluation that shows it): locate the
//                           fraction f at which the first zone reaches
//                           FV = Pf (break_location.hpp; one evaluation per
//                           trial) and take only f, the advance taken
//                           iterated to Eq. 35 before it is committed
//     commit_ice            wedges break, crushed ice clears (IceSheet::commit)
//     accept                the state and forces of what was taken; after a
//                           commit that changed the ice, nu_dot re-evaluated
//                           under the new edge for the next predictor
//   finish_step()           far ice thinned every 10 s, counters, every force
//                           and state checked finite (NumericalError), profile
// Non-converged iterations are counted, never hidden.
#pragma once

#include "levelice/engine/controls.hpp"
#include "levelice/engine/newmark.hpp"
#include "levelice/engine/scenario.hpp"
#include "levelice/engine/ship_forces.hpp"
#include "levelice/ice/ice_sheet.hpp"

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace levelice {

/// Numerical trouble at run time: names the step, the time and the quantity.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StepStats {
  int iterations = 0;        ///< force evaluations in the Newmark iterations of this step
  bool converged = true;     ///< every iteration of the step converged
  int located_breaks = 0;    ///< break events located inside the step
  std::size_t breaks = 0;    ///< wedges broken in this step
  std::size_t cleared = 0;   ///< crushed-ice nodes cleared in this step
  double residual = 0;       ///< last relative force change (Eq. 35)
};

/// Counters over the run (MODEL.md §8: reported, never hidden).
struct RunCounters {
  long steps = 0;
  long iterations = 0;
  long nonconverged_steps = 0;
  long breaks = 0;
  long located_breaks = 0;
  long far_conflicts = 0;
  long refined_nodes = 0;
};

/// Where a run's wall time goes, stage by stage (STYLE.md 13; Box2D's
/// b2Profile, MuJoCo's timers): steady_clock times (s) accumulated over the
/// run, and counters.  The stages nest:
///   step_s        step() in all
///     ice.refine_s  IceSheet::prepare (refine the edge near the hull)
///     iterate_s     advance(): the Newmark iterations and the located-break
///                   sub-steps, with their force evaluations, which hold
///       ice.contacts_s  find_contacts
///       ice.loads_s     evaluate_icebreaking
///     ice.commit_s  IceSheet::commit (wedges, crushed-ice clearing)
///     reevaluate_s  the force evaluation after a commit that changed the ice
/// Recording happens outside step() and is timed by its caller.  Reading
/// the clock never changes a result; ShipSimulation::set_timing(false)
/// stops the clock reads (counters still count).
struct StepProfile {
  double step_s = 0, iterate_s = 0, reevaluate_s = 0;
  long steps = 0;
  long evaluations = 0;        ///< force evaluations (iterations and re-evaluations)
  long contact_nodes = 0;      ///< ice nodes in contact at the end of each step, summed
  long zones = 0;              ///< contact zones at the end of each step, summed
  IceProfile ice;              ///< the ice stages and their counters
};

class ShipSimulation {
 public:
  /// Validates the scenario (InputError) and sets up ship, ice and state.
  explicit ShipSimulation(const Scenario& scenario);

  /// Advances by stepper.dt.  Throws NumericalError on NaN/inf.
  void step();

  double dt() const { return scenario_.stepper.dt; }
  double time() const { return static_cast<double>(counters_.steps) * scenario_.stepper.dt; }
  const Scenario& scenario() const { return scenario_; }
  const ShipModel& ship() const { return scenario_.ship; }
  const Hull& hull() const { return *scenario_.ship.hull; }
  const KinematicState& state() const { return state_; }
  /// Forces of the step's last iterate: within the tolerance epsilon of
  /// Eq. 35 of the forces at state() (state() is advanced with the
  /// acceleration they give), exactly at state() after a commit that
  /// changed the ice.
  const ForceBuffers& forces() const { return forces_; }
  const ControlState& controls() const { return controls_; }  ///< of the last step
  const StepStats& last_step() const { return last_; }
  const RunCounters& counters() const { return counters_; }
  /// Per-stage times and counters since construction.
  StepProfile profile() const;
  /// Turns the stage clock on or off (on by default).
  void set_timing(bool on);
  /// contacts and loads at state() (after the last commit)
  const IceEvaluation& ice_evaluation() const { return eval_; }
  const IceSheet* ice() const { return ice_ ? &*ice_ : nullptr; }
  /// Lindqvist's Rs used in the displacing force, N
  double submersion_resistance() const { return ctx_.submersion_resistance; }
  const Mat3& mass_matrix() const { return mass_; }

  /// The bending failures of the last step (time, wedge, area, outline), in
  /// the order they were committed; cleared at the start of every step, so
  /// a caller that wants them all reads them after each step (AttachedShip
  /// keeps a log).
  const std::vector<BreakEvent>& last_step_breaks() const { return last_breaks_; }

  /// Replaces the scenario's controls from now on (API users, e.g. a joystick);
  /// std::nullopt returns to the scenario's.  Takes effect at the next step.
  /// Taken as given (a test may feed NaN to provoke numerical trouble);
  /// checked_controls() is what an API boundary (AttachedShip::set_controls)
  /// passes instead.
  void set_controls(std::optional<ControlState> c) { override_ = c; }
  /// `c` checked and clamped for this ship: InputError naming "set_controls"
  /// for a propulsion outside [0, 1] or a rudder that is not finite; the
  /// rudder clamped to +-rudder.max_angle.
  ControlState checked_controls(ControlState c) const;

  /// A generalized force (F1, F2 in N, F6 in N m about z through the origin
  /// of B) in the body frame, added to the total in every force evaluation
  /// of the following steps until changed (ForceBuffers::external).  In
  /// towed mode it is recorded but does not move the ship.
  void set_external_force(const Vec3& tau_B) { ctx_.external = tau_B; }
  const Vec3& external_force() const { return ctx_.external; }

 private:
  struct Advance {
    KinematicState state;
    ForceBuffers forces;
    IceEvaluation eval;
    int iterations = 0;
    bool converged = true;
    bool stopped = false;   ///< left unconverged on purpose (Until); converged before a commit
    double residual = 0;
  };
  /// How far advance() iterates: to Eq. 35's convergence; or only until an
  /// evaluation shows a zone at FV >= Pf (a step whose failure is then
  /// located); or one evaluation (a trial of the location, whose g is all
  /// that is used unless it is the one committed).
  enum class Until { converged, failure, evaluated };
  // the stages of step(), in order (the design note above)
  void hold_controls(double t);
  void prepare_ice();
  /// Advances s by h; if a zone fails within it, by the fraction up to the
  /// first failure instead (`taken`).  Returns the advance to commit.
  Advance& advance_to_failure(const KinematicState& s, double h, StepStats& st, double& taken);
  CommitStats commit_ice(Advance& a, double t, StepStats& st);
  void accept(Advance& a, const CommitStats& cs, KinematicState& s);
  void finish_step(const KinematicState& s, const StepStats& st);
  /// Advances s by h into `a` (whose buffers are reused): the Newmark iteration.
  /// `predictor`: nu_dot(k+1) of the first trial (nu_dot(k) when null)
  void advance(const KinematicState& s, const ControlState& c, double h, Advance& a,
               const Vec3* predictor = nullptr, Until until = Until::converged) const;
  void reevaluate(KinematicState& s);
  void check_finite(const KinematicState& s, const ForceBuffers& f) const;

  Scenario scenario_;
  std::optional<IceSheet> ice_;
  ForceContext ctx_;
  Mat3 mass_, mass_inv_;
  KinematicState state_;
  ForceBuffers forces_;
  IceEvaluation eval_;
  Advance adv_a_, adv_b_;   // the step's trial advances (buffers reused from step to step)
  ControlState controls_;
  std::optional<ControlState> override_;
  ZigZag zigzag_;   ///< the zig-zag test's memory (ControlSpec::zigzag_heading)
  StepStats last_;
  std::vector<BreakEvent> last_breaks_;   // of the last step (buffer reused)
  RunCounters counters_;
  mutable StepProfile profile_;
  bool timing_ = true;
  double towed_heading_ = 0;
};

}  // namespace levelice
