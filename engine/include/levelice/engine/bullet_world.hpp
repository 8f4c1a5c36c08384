// The standalone world: levelice's own btDiscreteDynamicsWorld holding only
// the ship, stepped one stepper dt at a time (`levelice run`, the sweeps,
// the renderer).  It attaches the ship with the public API
// (attached_ship.hpp), so the standalone and the attached ways of running go
// through one code path and give the same numbers (DESIGN.md).
#pragma once

#include "levelice/engine/attached_ship.hpp"

#include <memory>

namespace levelice {

class StandaloneWorld {
 public:
  /// The ship starts at the scenario's initial pose.  Throws InputError.
  explicit StandaloneWorld(const Scenario& scenario);
  ~StandaloneWorld();
  StandaloneWorld(const StandaloneWorld&) = delete;
  StandaloneWorld& operator=(const StandaloneWorld&) = delete;

  /// One stepper dt: world->stepSimulation(dt, 0) (a single Bullet step).
  /// Throws NumericalError if the ship's step met numerical trouble.
  void step();
  /// `calls` stepSimulation calls of exactly `substeps` Bullet substeps each
  /// (time step (substeps + 1/2) dt, capped at substeps: see the .cpp for
  /// why n dt alone can lose a substep in float).  Throws NumericalError.
  void step_with_substeps(int calls, int substeps);

  ShipSimulation& simulation() { return ship_->simulation(); }
  const ShipSimulation& simulation() const { return ship_->simulation(); }
  btDiscreteDynamicsWorld& world() { return *world_; }
  btRigidBody& ship_body() { return hull_->body(); }
  AttachedShip& ship() { return *ship_; }
  const IceShipAction& action() const { return ship_->action(); }

 private:
  void check() const;

  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::unique_ptr<HullBody> hull_;
  std::unique_ptr<AttachedShip> ship_;
};

}  // namespace levelice
