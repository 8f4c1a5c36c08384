#include "levelice/engine/bullet_world.hpp"

namespace levelice {
namespace {
btScalar f(double v) { return static_cast<btScalar>(v); }
}  // namespace

StandaloneWorld::StandaloneWorld(const Scenario& scenario) {
  scenario.validate();   // before any Bullet object is made
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                     solver_.get(), config_.get());
  world_->setGravity(btVector3(0, 0, f(-scenario.water.gravity)));
  hull_ = std::make_unique<HullBody>(scenario);
  AttachOptions opt;
  opt.start = AttachOptions::Start::scenario_pose;
  // no break log: a run reads each step's breaks (ShipSimulation::
  // last_step_breaks, RunObserver), and a log nobody empties grows with every
  // break (its outline, ~1.6 kB each: 22 MB per 600 s of the transit)
  opt.log_breaks = false;
  ship_ = std::make_unique<AttachedShip>(*world_, hull_->body(), scenario, opt);
}

StandaloneWorld::~StandaloneWorld() {
  ship_.reset();   // detaches before the world goes
}

void StandaloneWorld::check() const {
  if (!ship_->numerical_error().empty()) throw NumericalError(ship_->numerical_error());
}

void StandaloneWorld::step() {
  world_->stepSimulation(f(simulation().dt()), 0);
  check();
}

void StandaloneWorld::step_with_substeps(int calls, int substeps) {
  // Bullet accumulates time in float: stepSimulation(n dt, n, dt) can run
  // n - 1 substeps when float(n dt) < n float(dt) (e.g. n = 9, dt = 0.05),
  // and the lost time never comes back because later calls are capped at n.
  // Asking for (n + 1/2) dt makes the floor n on the first call and n + 1
  // (capped to n, the excess dropped by Bullet) on every later one.
  const double dt = simulation().dt();
  for (int i = 0; i < calls; ++i) {
    world_->stepSimulation(f(dt * (substeps + 0.5)), substeps, f(dt));
    check();
  }
}

}  // namespace levelice
