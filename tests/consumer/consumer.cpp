// A Bullet user's program built against the installed levelice package
// (tools/test-consumer.sh).  It makes its own z-up world with its own
// bodies -- four 20 ft containers (on the ship's aft deck, or on a quay far
// off the track), three crates dropped on the quay, a static cone beside
// the track -- and its own pre-tick callback, attaches the ice to a hull
// body, steps the world at 60 Hz with up to 4 fixed substeps of 1/120 s
// (not a multiple of the ship's 5 ms), and checks:
//   - the ship's mean ice resistance over the scene's steady window is the
//     standalone `levelice run` figure given on the command line, within 1 %;
//   - its pre-tick callback ran once per Bullet substep, as the action did;
//   - containers on the deck felt the ship (they stay on the deck, carried
//     along) and the ship felt them (a non-zero external force); containers
//     on the quay rest there;
//   - the crates settled on the quay (the world's other bodies step as usual).
// With the containers on the deck, use a towed scene: 80 t of cargo changes
// a free ship's motion, and a free transit's 10 s mean resistance is chaotic
// at the few-% level (a 1e-4 m/s change of the initial speed moves it by
// 1.2 %), so only a ship whose motion is prescribed gives the standalone
// figure to 1 % with cargo on board.
//   usage: consumer REFERENCE_N SCENE DURATION_S STEADY_FROM_S deck|quay
// Prints one line of figures; exits 0 when every check passes, 1 otherwise.
#include <levelice/levelice.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace {

struct Bodies {
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> motions;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  btRigidBody& add(btDiscreteDynamicsWorld& w, std::unique_ptr<btCollisionShape> shape, const btVector3& p,
                   btScalar mass, const btVector3& v = btVector3(0, 0, 0)) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    btTransform tr;
    tr.setIdentity();
    tr.setOrigin(p);
    motions.push_back(std::make_unique<btDefaultMotionState>(tr));
    btRigidBody::btRigidBodyConstructionInfo info(mass, motions.back().get(), shape.get(), inertia);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    shapes.push_back(std::move(shape));
    bodies.back()->setLinearVelocity(v);
    w.addRigidBody(bodies.back().get());
    return *bodies.back();
  }
};

struct TickLog {
  long pre_ticks = 0;
};

bool check(bool ok, const char* what) {
  if (!ok) std::fprintf(stderr, "consumer: FAILED: %s\n", what);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6 || (std::string(argv[5]) != "deck" && std::string(argv[5]) != "quay")) {
    std::fprintf(stderr, "usage: consumer REFERENCE_N SCENE DURATION_S STEADY_FROM_S deck|quay\n"
                         "  (installed scenes: %s)\n", CONSUMER_SCENES_DIR);
    return 2;
  }
  const double reference = std::atof(argv[1]);
  const std::string scene = argv[2];
  const std::string duration = argv[3];
  const std::string steady_from = argv[4];
  const bool on_deck_run = std::string(argv[5]) == "deck";

  levelice::Scenario sc = levelice::load_scenario(scene);
  levelice::apply_overrides(sc, {"run.duration=" + duration, "run.steady_from=" + steady_from});

  // the user's world, z up
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, btScalar(-9.81)));
  TickLog log;
  world.setInternalTickCallback([](btDynamicsWorld* w, btScalar) { ++static_cast<TickLog*>(w->getWorldUserInfo())->pre_ticks; },
                                &log, true);

  // the ship: a hull body at the scene's start, the ice attached
  levelice::HullBody hull(sc);
  levelice::AttachedShip ship(world, hull.body(), sc);
  levelice::SteadyAccumulator steady(sc.run.steady_from);
  const long steps = std::lround(sc.run.duration / sc.stepper.dt);
  double max_external = 0;
  ship.set_on_step([&](const levelice::ShipSimulation& sim) {
    if (sim.counters().steps > steps) return;
    steady.add(sim);
    max_external = std::max(max_external, sim.forces().external.head<2>().norm());
  });

  // four 20 ft containers (6.06 x 2.44 x 2.59 m, 20 t): on the aft deck
  // (deck at z = 3 m + the hull shape's 0.04 m margin) moving with the ship,
  // or on the quay
  Bodies b;
  const btScalar u0 = static_cast<btScalar>(sc.initial.u);
  const btVector3 half(btScalar(3.03), btScalar(1.22), btScalar(1.295));
  std::vector<btRigidBody*> containers;
  for (int i = 0; i < 4; ++i) {
    const btScalar x = btScalar(-22 - 7 * (i / 2)), y = btScalar(i % 2 ? 2.5 : -2.5);
    if (on_deck_run)
      containers.push_back(&b.add(world, std::make_unique<btBoxShape>(half),
                                  btVector3(x, y, btScalar(3.04 + 1.295 + 0.005)), btScalar(2.0e4), btVector3(u0, 0, 0)));
    else
      containers.push_back(&b.add(world, std::make_unique<btBoxShape>(half),
                                  btVector3(x - 130, y + 60, btScalar(2 + 1.295 + 0.005)), btScalar(2.0e4)));
  }
  // a quay (its top at z = 2 m) with three crates dropped on it, and a cone beside the track
  b.add(world, std::make_unique<btBoxShape>(btVector3(30, 10, 2)), btVector3(-150, 60, 0), 0);
  std::vector<btRigidBody*> crates;
  for (int i = 0; i < 3; ++i)
    crates.push_back(&b.add(world, std::make_unique<btBoxShape>(btVector3(1, 1, 1)),
                            btVector3(-170, 60, btScalar(3.5 + 2.5 * i)), 500));
  b.add(world, std::make_unique<btConeShapeZ>(btScalar(6), btScalar(12)), btVector3(80, 40, 0), 0);

  // the user's stepping: 60 Hz, up to 4 substeps of 1/120 s
  long substeps = 0, calls_with_two = 0;
  while (ship.simulation().counters().steps < steps && ship.numerical_error().empty()) {
    const int n = world.stepSimulation(btScalar(1.0 / 60.0), 4, btScalar(1.0 / 120.0));
    substeps += std::min(n, 4);
    if (n >= 2) ++calls_with_two;
  }
  const levelice::SteadyStatistics st = steady.result();
  const double diff = (st.ice_resistance - reference) / reference;

  bool ok = true;
  ok &= check(ship.numerical_error().empty(), "no numerical trouble");
  ok &= check(std::abs(diff) < 0.01, "mean ice resistance within 1 % of the standalone run");
  ok &= check(log.pre_ticks > 0 && log.pre_ticks == substeps && log.pre_ticks == ship.action().substeps(),
              "the user's pre-tick callback ran once per substep");
  ok &= check(world.getWorldUserInfo() == &log, "the world's user info is the user's");
  ok &= check(calls_with_two > 0, "maxSubSteps > 1 was used");
  const levelice::KinematicState& s = ship.state();
  int placed = 0;   // containers where they belong
  for (btRigidBody* c : containers) {
    const btVector3 p = c->getWorldTransform().getOrigin();
    const levelice::Vec2 p_B = s.eta.to_body({p.x(), p.y()});
    if (on_deck_run && p.z() > 4.0f && p.z() < 4.7f && p_B.x() > -39.5 && p_B.x() < 0 && std::abs(p_B.y()) < 7) ++placed;
    if (!on_deck_run && std::abs(p.z() - btScalar(3.295)) < 0.05f && std::abs(p.y() - btScalar(60)) < 4) ++placed;
  }
  ok &= check(placed == 4, on_deck_run ? "the containers are still on the aft deck" : "the containers rest on the quay");
  if (on_deck_run) ok &= check(max_external > 0, "the ship felt the containers");
  else ok &= check(max_external == 0, "the ship felt nothing (nothing touched it)");
  const btScalar top = crates.back()->getWorldTransform().getOrigin().z();
  ok &= check(std::abs(top - btScalar(7.0)) < 0.1f, "the crates settled on the quay");

  std::printf("consumer: %s: mean ice resistance %.1f kN attached vs %.1f kN standalone (%+.3f %%) over [%g, %g] s; "
              "%ld Bullet substeps, %ld pre-ticks, %ld ship steps; %d of 4 containers on the %s, "
              "max contact force on the ship %.1f kN; top crate at z = %.3f m: %s\n",
              sc.name.c_str(), st.ice_resistance / 1e3, reference / 1e3, 100 * diff, st.window_start, st.window_end, substeps,
              log.pre_ticks, ship.simulation().counters().steps, placed, on_deck_run ? "deck" : "quay", max_external / 1e3,
              static_cast<double>(top), ok ? "ok" : "FAILED");
  ship.detach();
  for (auto& body : b.bodies) world.removeRigidBody(body.get());
  return ok ? 0 : 1;
}
