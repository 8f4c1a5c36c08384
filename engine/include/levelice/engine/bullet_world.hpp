// Bullet adapters (the only place in engine/ with Bullet types, STYLE.md 8).
//
// The ship is one btRigidBody.  It is kinematic (CF_KINEMATIC_OBJECT): our
// Newmark stepper moves it with the exact 3-DOF mass matrix M + A (Bullet has
// scalar mass and diagonal inertia only, PLATFORM.md), and Bullet keeps its
// broadphase entry, its contacts with the world's other bodies and its
// transform.  Its world transform, motion state and velocities mirror the
// simulation state after every step (z = 0, no roll or pitch in 3 DOF).
//
// IceShipAction is a btActionInterface (as btRaycastVehicle is): added to a
// btDiscreteDynamicsWorld it advances the ship by one Newmark step on every
// Bullet substep, after that substep's integration.  It takes neither of the
// world's tick callbacks, which stay the user's.  The Bullet substep must
// equal the stepper's dt (checked to float precision); the stepper uses its
// own double dt, not Bullet's float one.
#pragma once

#include "levelice/engine/simulation.hpp"

#include <BulletDynamics/Dynamics/btActionInterface.h>
#include <btBulletDynamicsCommon.h>

#include <memory>

namespace levelice {

/// Mirrors a simulation state into a Bullet body (double -> btScalar).
void write_body_state(const ShipSimulation& sim, btRigidBody& body);

/// A convex hull shape of the waterline extruded from the draught to
/// `freeboard` above the waterline (m), in the body frame (z up).
std::unique_ptr<btConvexHullShape> make_hull_shape(const Hull& hull, double draught,
                                                   double freeboard);

class IceShipAction : public btActionInterface {
 public:
  IceShipAction(ShipSimulation& sim, btRigidBody& body);
  void updateAction(btCollisionWorld* world, btScalar dt) override;
  void debugDraw(btIDebugDraw*) override {}
  long substeps() const { return substeps_; }

 private:
  ShipSimulation& sim_;
  btRigidBody& body_;
  long substeps_ = 0;
};

/// The standalone world: a btDiscreteDynamicsWorld holding the kinematic
/// ship body, stepped one stepper dt per step().
class StandaloneWorld {
 public:
  explicit StandaloneWorld(const Scenario& scenario);
  ~StandaloneWorld();
  StandaloneWorld(const StandaloneWorld&) = delete;
  StandaloneWorld& operator=(const StandaloneWorld&) = delete;

  /// One stepper dt: world->stepSimulation(dt, 0) (a single Bullet step).
  void step();
  /// `calls` stepSimulation calls of exactly `substeps` Bullet substeps each
  /// (time step (substeps + 1/2) dt, capped at substeps: see the .cpp for
  /// why n dt alone can lose a substep in float).
  void step_with_substeps(int calls, int substeps);

  ShipSimulation& simulation() { return *sim_; }
  const ShipSimulation& simulation() const { return *sim_; }
  btDiscreteDynamicsWorld& world() { return *world_; }
  btRigidBody& ship_body() { return *body_; }
  const IceShipAction& action() const { return *action_; }

 private:
  std::unique_ptr<ShipSimulation> sim_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::unique_ptr<btConvexHullShape> shape_;
  std::unique_ptr<btDefaultMotionState> motion_;
  std::unique_ptr<btRigidBody> body_;
  std::unique_ptr<IceShipAction> action_;
};

}  // namespace levelice
