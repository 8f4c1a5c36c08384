// The public Bullet API: the level-ice model attached to a ship body in a
// user's own btDiscreteDynamicsWorld, the way btRaycastVehicle plugs in (one
// btActionInterface; the world's tick callbacks, its stepping and its other
// bodies stay the user's).  README.md "Plugging into a Bullet world" has the
// same example and a longer walk-through.
//
//   levelice::Scenario sc = levelice::load_scenario("scenes/transit.toml"); // ship, ice, stepper
//   levelice::HullBody hull(sc);                          // a hull body (or your own, mass 0)
//   levelice::AttachedShip ship(world, hull.body(), sc);  // adds the body and one action
//   ship.set_controls(levelice::ControlState{1.0, 0.2});  // propulsion k, rudder angle (rad)
//   world.stepSimulation(1.f / 60, 4, 1.f / 120);         // any stepping: the ship follows
//   double R = -ship.forces().ice()(0);                   // surge ice resistance, N
//
// Frames.  The world must be z-up (the ice sheet is the plane z = const,
// MODEL.md §1); a gravity with a horizontal component is refused.  The
// body's frame is the ship's body frame B: origin at the centre of gravity on
// the waterline, x forward, y to port, z up (put a shape modelled in another
// frame in a btCompoundShape with a child transform).  The body's origin
// keeps the height z it had when attached (the waterline of your world).
//
// Attaching.  The ship starts at the body's pose (x, y and yaw; the
// scenario's initial x, y and heading are replaced; AttachOptions::start)
// with the scenario's initial velocities, and the scenario's ice edge is laid
// ahead of it.  The body is made kinematic (CF_KINEMATIC_OBJECT, mass 0,
// kept asleep: see "The body's velocity") and added to the world if it is
// not in it; one IceShipAction is added.  Nothing else in the world is
// touched.
//
// Time.  Each Bullet substep (any stepSimulation(timeStep, maxSubSteps,
// fixedTimeStep), including maxSubSteps = 0) runs as many ship steps of the
// scenario's dt as fit into the world's elapsed time: a clock accumulates
// the substeps and a ship step is taken whenever a whole dt has accumulated
// (a float substep within 1e-6 dt of a multiple of dt counts as that
// multiple, so a substep of float(dt) runs exactly one ship step).  The
// ship's time therefore trails the world's by lag() in [0, dt), and the body
// is shown at the world's time: its transform and velocities are the ship
// state advanced over lag() at constant acceleration (Eq. 29-30 with
// nu_dot(k+1) = nu_dot(k)), exactly the state when lag() = 0.  The ship's
// dynamics use the stepper's double dt only, never Bullet's float dt, so a
// run gives the same ship steps however the world is stepped.
//
// Other bodies.  The ship stays a body Bullet's collision detection sees:
// dynamic bodies collide with it and rest on it, carried by its velocity
// through friction.  What the ship feels: after each substep's solve, the
// contact impulses Bullet applied to dynamic bodies touching the ship
// (normal and friction, every contact point of every manifold) are summed,
// reversed and fed to the ship's own steps over that substep as an external
// force (ForceBuffers::external: F1, F2 and the yaw moment F6 about the
// origin of B; their vertical parts and roll/pitch moments have no degree of
// freedom in 3 DOF and are dropped).  The impulse is delivered in full: if a
// substep is shorter than dt it carries over to the next ship step.
// Bullet computes these impulses treating the ship as of infinite mass, as
// for any kinematic body, so the ship's reaction is exact for bodies much
// lighter than the ship.  Static and kinematic bodies (a pier, a cone) are
// not felt: Bullet makes no contact response between two bodies of
// infinite mass, and the ship passes through them; steer clear of them.
// Rolling-friction torques are not collected.
//
// The body's velocity.  The action sets the ship's exact velocity (at the
// world's time) after every substep, and it is what Bullet's solver uses for
// the contacts of the next.  For that, the body is kept ISLAND_SLEEPING:
// Bullet otherwise recomputes an awake kinematic body's velocity at the
// start of every stepSimulation call from its motion over the previous call
// (btRigidBody::saveKinematicState), and in float the yaw rate from a
// quaternion difference over one frame is coarse: measured over 1/60 s,
// yaw rates of 0.0005 to 0.02 rad/s all come out as 0 and 0.05 as 0.041
// (the deck then jerks under the bodies on it every first substep).
// Because it sleeps, the action updates the body's broadphase box itself and
// wakes the sleeping dynamic bodies that touch it when it moves (a hull point
// faster than 1e-5 m/s), as Bullet does for an awake kinematic body.
// (isActive() on the hull body is false.)
//
// Detaching (detach() or the destructor) removes the action, removes the
// body if attach added it, and restores the body's collision flags, mass and
// inertia (as Bullet reports them: 1/inverse, exact for masses whose
// reciprocal is exact), activation state and deactivation time; the body
// keeps the pose and velocity the ship had.  The world must outlive the
// AttachedShip, or detach() must be called before the world goes.
//
// Errors.  Bad scenarios throw InputError (levelice/error.hpp) and a bad
// world or body std::invalid_argument, both before anything is changed.
// Numerical trouble during a step (ShipSimulation throws NumericalError)
// does not escape stepSimulation: the ship stops where it was, further
// substeps leave it there, and numerical_error() holds the message.
#pragma once

#include "levelice/config.hpp"
#include "levelice/engine/simulation.hpp"

#include <BulletDynamics/Dynamics/btActionInterface.h>
#include <btBulletDynamicsCommon.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <optional>
#include <string>
#include <utility>
#include <vector>

// Float and double Bullet must not be mixed (PLATFORM.md: nothing else checks
// it; the two builds have the same symbol names).  levelice records the
// precision it was built with in levelice/config.hpp.
static_assert(sizeof(btScalar) == (LEVELICE_BULLET_DOUBLE_PRECISION ? sizeof(double) : sizeof(float)),
              "levelice: Bullet precision mismatch: levelice was built with " LEVELICE_BULLET_PRECISION_NAME
              " and this file is compiled with the other precision (BT_USE_DOUBLE_PRECISION must be defined "
              "exactly when levelice's Bullet is double). Use one Bullet build (Debian: bullet.pc is float, "
              "bullet-float64.pc is double), or rebuild levelice with the other LEVELICE_BULLET_DOUBLE");

namespace levelice {

/// Deck height of HullBody's shape above the waterline, m (a Decision: the
/// paper gives no freeboard; Tor Viking II's aft deck is about this high).
inline constexpr double kDefaultFreeboard = 3.0;

/// A convex hull shape of the waterline extruded from the draught below to
/// `freeboard` above the waterline (m), in the body frame (z up).
std::unique_ptr<btConvexHullShape> make_hull_shape(const Hull& hull, double draught,
                                                   double freeboard);

/// Mirrors a kinematic state into a Bullet body at height z (double -> btScalar):
/// world transform, motion state, linear velocity (nu rotated into E) and yaw rate.
void write_body_state(const KinematicState& s, double z, btRigidBody& body);

/// A hull body ready to attach: make_hull_shape of the ship's waterline (from
/// the draught to `freeboard`), a btDefaultMotionState, mass 0.  Owns all
/// three; it is not added to any world (AttachedShip does that).
class HullBody {
 public:
  /// At `pose` (its z is the waterline height).  Throws InputError if the
  /// ship has no hull.
  HullBody(const ShipModel& ship, const btTransform& pose, double freeboard = kDefaultFreeboard);
  /// At the scenario's initial pose (x, y, heading) at z = 0.
  explicit HullBody(const Scenario& scenario, double freeboard = kDefaultFreeboard);
  ~HullBody();
  HullBody(const HullBody&) = delete;
  HullBody& operator=(const HullBody&) = delete;

  btRigidBody& body() { return *body_; }
  const btRigidBody& body() const { return *body_; }
  btConvexHullShape& shape() { return *shape_; }

 private:
  std::unique_ptr<btConvexHullShape> shape_;
  std::unique_ptr<btDefaultMotionState> motion_;
  std::unique_ptr<btRigidBody> body_;
};

/// The btActionInterface that advances the ship (see the note at the top of
/// this file for the clock and the contact forces).  AttachedShip owns one
/// and registers it; use AttachedShip rather than this class directly.
class IceShipAction : public btActionInterface {
 public:
  /// Mirrors the simulation's state into `body` at height `z` right away.
  IceShipAction(ShipSimulation& sim, btRigidBody& body, double z);

  void updateAction(btCollisionWorld* world, btScalar dt) override;
  /// Draws the ice edge (light blue) at the body's height.
  void debugDraw(btIDebugDraw* drawer) override;

  long substeps() const { return substeps_; }         ///< Bullet substeps seen
  double lag() const { return pending_; }              ///< world time - ship time, s, in [0, dt)
  double world_time() const { return sim_.time() + pending_; }
  /// Contact impulse the ship felt in the last substep: (Jx, Jy) in E, N s,
  /// and the moment about z through the ship's origin, N m s.
  const Vec3& last_contact_impulse() const { return last_impulse_E_; }
  const std::string& error() const { return error_; }
  /// Called after every ship step, from inside stepSimulation (before the
  /// body is written): read the simulation, do not change the world.
  void set_on_step(std::function<void(const ShipSimulation&)> f) { on_step_ = std::move(f); }
  /// true (the default): every step's breaks (ShipSimulation::
  /// last_step_breaks) are appended to a log that take_breaks() empties;
  /// false: none are kept (on_step still sees each step's).
  void set_log_breaks(bool keep) { log_breaks_ = keep; }
  /// The logged breaks since the last call.
  std::vector<BreakEvent> take_breaks() { return std::exchange(break_log_, {}); }

 private:
  Vec3 collect_contact_impulse(btCollisionWorld* world) const;
  void mirror();
  void keep_asleep(btCollisionWorld* world);

  ShipSimulation& sim_;
  btRigidBody& body_;
  double z_;
  double hull_radius_ = 0;         // farthest waterline node from the origin, m
  double pending_ = 0;             // accumulated world time not yet stepped, s
  Vec3 bank_E_ = Vec3::Zero();     // contact impulse not yet delivered (E; z: moment)
  Vec3 last_impulse_E_ = Vec3::Zero();
  long substeps_ = 0;
  std::string error_;
  std::function<void(const ShipSimulation&)> on_step_;
  bool log_breaks_ = true;
  std::vector<BreakEvent> break_log_;
};

struct AttachOptions {
  /// Where the ship starts: at the body's pose (x, y and yaw of its world
  /// transform replace the scenario's initial x, y and heading) or at the
  /// scenario's initial pose (the body is moved there).  The body's z is kept
  /// either way.
  enum class Start { body_pose, scenario_pose };
  Start start = Start::body_pose;
  /// Broadphase filter for a body that attach adds to the world; -1: Bullet's
  /// default for a kinematic body (group StaticFilter, mask AllFilter ^
  /// StaticFilter).  A body already in the world keeps its filter.
  int collision_group = -1, collision_mask = -1;
  /// false: break events are not logged (take_breaks() then returns none;
  /// on_step still sees each step's in ShipSimulation::last_step_breaks()).
  bool log_breaks = true;
};

/// The ice model attached to a ship body in a user's world (the note at the
/// top of this file says what attaching does, how time runs, what the ship
/// feels and how it detaches).  Not copyable or movable: the world holds a
/// pointer to its action.
class AttachedShip {
 public:
  /// Attaches.  Throws InputError for an invalid scenario (the ship without a
  /// hull included) and std::invalid_argument for a world whose gravity is
  /// not along -z, a body without a collision shape, a tilted body (z axis
  /// not up) or a body another AttachedShip holds now; nothing is changed
  /// then.
  AttachedShip(btDiscreteDynamicsWorld& world, btRigidBody& body, const Scenario& scenario,
               const AttachOptions& options = {});
  ~AttachedShip();
  AttachedShip(const AttachedShip&) = delete;
  AttachedShip& operator=(const AttachedShip&) = delete;

  /// Removes what attach added and restores the body (idempotent).
  void detach();
  bool attached() const { return world_ != nullptr; }

  // -- controls -----------------------------------------------------------
  /// Propulsion k in [0, 1] and rudder angle (rad, + to port, clamped to the
  /// ship's rudder limit) from the next ship step on (InputError for a
  /// propulsion outside [0, 1] or a rudder that is not finite),
  /// replacing the scenario's controls (autopilot, rudder step);
  /// std::nullopt returns to them.
  void set_controls(std::optional<ControlState> c) {
    sim_->set_controls(c ? std::optional<ControlState>(sim_->checked_controls(*c)) : std::nullopt);
  }
  const ControlState& controls() const { return sim_->controls(); }   ///< of the last step

  // -- outputs --------------------------------------------------------------
  const ShipSimulation& simulation() const { return *sim_; }
  ShipSimulation& simulation() { return *sim_; }
  const KinematicState& state() const { return sim_->state(); }      ///< at time()
  /// Forces by mechanism of the last ship step (ForceBuffers), N and N m,
  /// body frame; `external` is what the ship felt from other bodies.
  const ForceBuffers& forces() const { return sim_->forces(); }
  /// Bending failures since the last call (time, wedge outline, area).
  std::vector<BreakEvent> take_breaks() { return action_->take_breaks(); }
  /// Turns the break log on or off (AttachOptions::log_breaks; a
  /// StandaloneWorld starts with it off).  A log that is on and never taken
  /// grows by each break's outline.
  void set_log_breaks(bool keep) { action_->set_log_breaks(keep); }
  /// The ice edge for drawing (earth frame x, y; draw it at the body's
  /// height): ice_edge().polyline() gives its nodes from head to tail.
  /// Not for an open-water scenario (ice_sheet.open_water): throws std::logic_error.
  const IceEdge& ice_edge() const {
    if (!sim_->ice()) throw std::logic_error("AttachedShip::ice_edge: the scenario is open water (ice_sheet.open_water)");
    return sim_->ice()->edge();
  }
  double time() const { return sim_->time(); }                        ///< ship time, s
  double world_time() const { return action_->world_time(); }         ///< time the world has run since attach, s
  const IceShipAction& action() const { return *action_; }
  btRigidBody& body() { return *body_; }
  /// Empty, or the NumericalError message that stopped the ship.
  const std::string& numerical_error() const { return action_->error(); }
  /// Called after every ship step, e.g. to record a time series (from
  /// inside stepSimulation: read the simulation, do not change the world).
  void set_on_step(std::function<void(const ShipSimulation&)> f) { action_->set_on_step(std::move(f)); }

 private:
  struct SavedBody {
    int collision_flags = 0;
    int activation_state = 0;
    btScalar deactivation_time = 0;
    btScalar mass = 0;
    btVector3 local_inertia{0, 0, 0};
    bool was_in_world = false;
  };

  btDiscreteDynamicsWorld* world_;
  btRigidBody* body_;
  SavedBody saved_;
  std::unique_ptr<ShipSimulation> sim_;
  std::unique_ptr<IceShipAction> action_;
};

}  // namespace levelice
