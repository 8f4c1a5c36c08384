#include "levelice/engine/bullet_world.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace levelice {
namespace {
btScalar f(double v) { return static_cast<btScalar>(v); }
}  // namespace

void write_body_state(const ShipSimulation& sim, btRigidBody& body) {
  const KinematicState& s = sim.state();
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(btVector3(f(s.eta.x), f(s.eta.y), 0));
  tr.setRotation(btQuaternion(btVector3(0, 0, 1), f(s.eta.psi)));
  body.setWorldTransform(tr);
  if (body.getMotionState()) body.getMotionState()->setWorldTransform(tr);
  const Vec2 v_E = s.eta.rotate_to_earth({s.nu(0), s.nu(1)});
  body.setLinearVelocity(btVector3(f(v_E.x()), f(v_E.y()), 0));
  body.setAngularVelocity(btVector3(0, 0, f(s.nu(2))));
}

std::unique_ptr<btConvexHullShape> make_hull_shape(const Hull& hull, double draught,
                                                   double freeboard) {
  auto shape = std::make_unique<btConvexHullShape>();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2& p = hull.node(i);
    shape->addPoint(btVector3(f(p.x()), f(p.y()), f(-draught)), false);
    shape->addPoint(btVector3(f(p.x()), f(p.y()), f(freeboard)), false);
  }
  shape->recalcLocalAabb();
  shape->optimizeConvexHull();
  return shape;
}

IceShipAction::IceShipAction(ShipSimulation& sim, btRigidBody& body) : sim_(sim), body_(body) {}

void IceShipAction::updateAction(btCollisionWorld*, btScalar dt) {
  if (std::abs(static_cast<double>(dt) - sim_.dt()) > 1e-6 * sim_.dt() + 1e-9) {
    std::ostringstream m;
    m << "levelice: the Bullet substep (" << dt << " s) must equal the stepper's dt ("
      << sim_.dt() << " s): step the world with stepSimulation(n*dt, n, dt)";
    throw std::invalid_argument(m.str());
  }
  sim_.step();
  ++substeps_;
  write_body_state(sim_, body_);
}

StandaloneWorld::StandaloneWorld(const Scenario& scenario)
    : sim_(std::make_unique<ShipSimulation>(scenario)) {
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                     solver_.get(), config_.get());
  world_->setGravity(btVector3(0, 0, f(-scenario.water.gravity)));
  const ShipModel& ship = sim_->ship();
  shape_ = make_hull_shape(sim_->hull(), ship.dims.draught, 3.0);
  btTransform tr;
  tr.setIdentity();
  motion_ = std::make_unique<btDefaultMotionState>(tr);
  btRigidBody::btRigidBodyConstructionInfo info(0, motion_.get(), shape_.get());
  body_ = std::make_unique<btRigidBody>(info);
  body_->setCollisionFlags(body_->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  body_->setActivationState(DISABLE_DEACTIVATION);
  write_body_state(*sim_, *body_);
  world_->addRigidBody(body_.get());
  action_ = std::make_unique<IceShipAction>(*sim_, *body_);
  world_->addAction(action_.get());
}

StandaloneWorld::~StandaloneWorld() {
  world_->removeAction(action_.get());
  world_->removeRigidBody(body_.get());
}

void StandaloneWorld::step() { world_->stepSimulation(f(sim_->dt()), 0); }

void StandaloneWorld::step_with_substeps(int calls, int substeps) {
  // Bullet accumulates time in float: stepSimulation(n dt, n, dt) can run
  // n - 1 substeps when float(n dt) < n float(dt) (e.g. n = 9, dt = 0.05),
  // and the lost time never comes back because later calls are capped at n.
  // Asking for (n + 1/2) dt makes the floor n on the first call and n + 1
  // (capped to n, the excess dropped by Bullet) on every later one.
  for (int i = 0; i < calls; ++i)
    world_->stepSimulation(f(sim_->dt() * (substeps + 0.5)), substeps, f(sim_->dt()));
}

}  // namespace levelice
