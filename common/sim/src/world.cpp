/// The simulated world (behaviour: world.hpp).
#include "ftwire/sim/world.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/presets.hpp"

#if FTWIRE_SIM_HAVE_COLLISION
#include "ftwire/collision/checker.hpp"
#endif

namespace ftwire::sim {

Pose WorldConfig::default_base() {
  Pose T = Pose::Identity();
  T.translation() = Vec3(0.0, 0.0, 1.0);
  return T;
}

WorldConfig WorldConfig::from_preset(const std::string& name) {
  WorldConfig c;
  c.preset = name;
  c.wire = sim::preset(name);
  return c;
}

std::optional<std::string> WorldConfig::validate() const {
  if (auto e = wire.validate()) return e;
  if (!gravity.allFinite()) return std::string("gravity must be finite");
  const Mat3 R = base_in_world.linear();
  if (!base_in_world.matrix().allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > 1e-6 ||
      R.determinant() < 0)
    return std::string("base must be a rigid transform");
  if (rod_steps != 0 && (rod_steps < 20 || rod_steps > 100000))
    return std::string("rod_steps must be 0 (the model's rule) or in [20, 100000]");
  if (truth_points < 2 || truth_points > 10000) return std::string("truth_points must be in [2, 10000]");
  if (auto e = sensor.validate()) return e;
  if (auto e = mocap.validate()) return e;
  if (auto e = arm.validate()) return e;
  if (!(contact.preload >= 0 && contact.stiffness >= 0 && contact.max_force >= 0 && contact.margin >= 0))
    return std::string("contact: preload, stiffness, max_force and margin must be >= 0");
  if (!(continuation.max_rotation > 0 && continuation.max_translation > 0 && continuation.max_halvings >= 0))
    return std::string("continuation: max_rotation and max_translation must be > 0");
  return std::nullopt;
}

struct World::Impl {
  WorldConfig cfg;
  Vec3 g_base;
  Arm arm;
  FtSensor sensor;
  Mocap mocap;
#if FTWIRE_SIM_HAVE_COLLISION
  collision::Scene scene;
  std::unique_ptr<collision::CollisionChecker> checker;
#endif
  std::int64_t t_ns = 0;
  std::int64_t next_sensor_ns = 0;
  std::int64_t next_mocap_ns = 0;
  std::uint64_t steps = 0;
  Vec6 a = Vec6::Zero();
  Pose b = Pose::Identity();
  std::vector<Vec3> points;
  bool stable = true;
  double energy = 0.0;
  Vec6 contact_wrench = Vec6::Zero();
  bool in_contact = false;
  int snaps = 0;
  bool goal_pending = false;
  std::vector<WrenchSample> wrench_out;
  std::vector<MarkerFrame> marker_out;
  std::vector<Event> events;

  Impl(const WorldConfig& c, const Vec3& g, const Pose& b0)
      : cfg(c),
        g_base(g),
        arm(c.arm, b0, c.base_in_world, c.wire.L, c.seed),
        sensor(c.sensor, c.seed),
        mocap(c.mocap, c.seed) {}

  std::vector<Vec3> shape(const Vec6& wrench) const {
    rod::ForwardOptions o = cfg.wire.model_options(g_base, cfg.rod_steps);
    o.points = std::max(2, cfg.truth_points);
    o.jacobian = false;
    o.stability = false;
    return rod::forward(cfg.wire.params(), wrench, o).points;
  }

  void emit(EventType type, const std::string& msg) {
    Event e;
    e.type = type;
    e.stamp_ns = t_ns;
    e.message = msg;
    events.push_back(std::move(e));
  }
};

World::World(const WorldConfig& config) {
  WorldConfig c = config;
  if (auto e = c.validate()) throw std::invalid_argument(*e);
  const Vec3 g = rod::gravity_in_base(c.base_in_world, c.gravity);
  Vec6 a0;
  Pose b0;
  if (c.initial_a) {
    const rod::ForwardResult r =
        rod::forward(c.wire.params(), *c.initial_a, c.wire.model_options(g, c.rod_steps));
    if (!r.ok) throw std::invalid_argument("initial_a: " + r.error);
    if (!r.stable) throw std::invalid_argument("initial_a: the equilibrium is unstable");
    a0 = *c.initial_a;
    b0 = r.tip;
  } else {
    b0 = Pose::Identity();
    b0.translation() = Vec3(0.6 * c.wire.L, 0.1 * c.wire.L, 0.0);
    b0.linear() = Eigen::AngleAxisd(-0.6, Vec3::UnitZ()).toRotationMatrix();
    if (c.initial_b) b0 = *c.initial_b;
    SolveOptions so = c.continuation.solve;
    so.steps = c.rod_steps;
    const Equilibrium e = solve_cold(c.wire, g, b0, so, c.seed);
    if (!e.converged || !e.stable)
      throw std::invalid_argument("initial_b: no stable equilibrium (" + e.error + ")");
    a0 = e.a;
  }
  c.continuation.solve.steps = c.rod_steps;
  impl_ = std::make_unique<Impl>(c, g, b0);
  impl_->a = a0;
  impl_->b = b0;
  impl_->points = impl_->shape(a0);
  impl_->next_sensor_ns = impl_->sensor.period_ns();
  impl_->next_mocap_ns = impl_->mocap.period_ns();
#if FTWIRE_SIM_HAVE_COLLISION
  collision::CheckerOptions co;
  co.radius = c.wire.radius;
  co.margin = c.contact.margin;
  impl_->checker = std::make_unique<collision::CollisionChecker>(impl_->scene, co);
#endif
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

CommandResult World::command(const Pose& b_target) {
  Impl& m = *impl_;
  CommandResult r = m.arm.command(b_target);
  if (r.accepted) {
    std::ostringstream os;
    os.precision(4);
    os << "goal (" << r.goal.translation().transpose() << ") m in the base frame";
    m.emit(EventType::kCommandAccepted, os.str());
    m.goal_pending = true;
  } else {
    m.emit(EventType::kCommandRefused, "command refused: " + r.reason);
  }
  return r;
}

void World::hold() {
  Impl& m = *impl_;
  m.arm.halt();
  m.goal_pending = false;
}

#if FTWIRE_SIM_HAVE_COLLISION
void World::set_scene(const collision::Scene& scene) {
  if (auto e = scene.validate()) throw std::invalid_argument("scene: " + *e);
  Impl& m = *impl_;
  m.scene = scene;
  collision::CheckerOptions co;
  co.radius = m.cfg.wire.radius;
  co.margin = m.cfg.contact.margin;
  m.checker = std::make_unique<collision::CollisionChecker>(m.scene, co);
}
#endif

void World::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("step: dt must be > 0 s");
  Impl& m = *impl_;
  const std::int64_t t0 = m.t_ns;
  const std::int64_t t1 = t0 + std::max<std::int64_t>(1, std::llround(dt * 1e9));
  const Vec6 a_tot0 = m.a + m.contact_wrench;
  const std::vector<Vec3> pts0 = m.points;
  bool jumped = false;
  ++m.steps;
  m.t_ns = t1;

  const Pose b_new = m.arm.advance(dt);
  if (geometry::log_se3(m.b.inverse() * b_new).norm() > 1e-15) {
    const ContinuationResult res = continue_motion(m.cfg.wire, m.g_base, m.a, m.b, b_new, m.cfg.continuation,
                                                   m.cfg.seed + 1000003 * m.steps);
    Vec6 a_c = res.a;
    Pose b_c = res.b;
    if (!res.ok) {
      m.emit(EventType::kSolverFailure,
             (res.solver_failed ? std::string("") : std::string("no stable equilibrium: ")) + res.error +
                 "; arm stopped");
      m.arm.block(res.b, res.solver_failed ? "equilibrium solver failed" : "no stable equilibrium");
    }
    const std::vector<Vec3> pts_c = m.shape(a_c);
    bool blocked = false;
#if FTWIRE_SIM_HAVE_COLLISION
    if (m.checker && !m.scene.obstacles.empty()) {
      const collision::CheckResult cr = m.checker->check(pts_c, b_c);
      if (cr.in_collision && !cr.contacts.empty()) {
        blocked = true;
        const collision::Contact* deepest = &cr.contacts.front();
        for (const auto& ct : cr.contacts)
          if (ct.distance < deepest->distance) deepest = &ct;
        const double pen = std::max(0.0, m.cfg.contact.margin - deepest->distance);
        const double F =
            std::min(m.cfg.contact.max_force, m.cfg.contact.preload + m.cfg.contact.stiffness * pen);
        const double n_seg = static_cast<double>(pts_c.size() - 1);
        const double s_c = deepest->segment >= 0 ? (deepest->segment + 0.5) / n_seg : 1.0;
        const Vec3 force = (1.0 - s_c) * F * deepest->normal;
        Vec6 cw;
        cw.head<3>() = deepest->point_wire.cross(force);
        cw.tail<3>() = force;
        m.contact_wrench = cw;
        m.arm.block(m.b, "collision with '" + deepest->name + "'");
        if (!m.in_contact) {
          Event e;
          e.type = EventType::kCollision;
          e.stamp_ns = t1;
          e.message = "contact with '" + deepest->name + "', motion stopped";
          e.obstacle = deepest->name;
          e.point = deepest->point_wire;
          e.normal = deepest->normal;
          m.events.push_back(e);
        }
        m.in_contact = true;
      }
    }
#endif
    if (!blocked) {
      if (m.in_contact) m.emit(EventType::kCollisionCleared, "contact cleared");
      m.in_contact = false;
      m.contact_wrench.setZero();
      for (const Snap& s : res.snaps) {
        Event e;
        e.type = EventType::kSnap;
        e.stamp_ns = t1;
        std::ostringstream os;
        os.precision(3);
        os << "snap (" << s.reason << "), Δâ = " << distance(m.cfg.wire, s.a_before, s.a_after) << ", "
           << s.candidates << " stable candidates";
        e.message = os.str();
        e.a_before = s.a_before;
        e.a_after = s.a_after;
        m.events.push_back(e);
        ++m.snaps;
        jumped = true;
      }
      m.a = a_c;
      m.b = b_c;
      m.points = pts_c;
      m.stable = res.stable;
      m.energy = res.energy;
    }
  }
  if (m.goal_pending && !m.arm.state().moving && !m.arm.state().blocked) {
    m.goal_pending = false;
    m.emit(EventType::kGoalReached, "goal reached");
  }

  // Outputs due in (t0, t1].
  const Vec6 a_tot1 = m.a + m.contact_wrench;
  auto lerp = [&](std::int64_t ts) {
    return jumped ? 1.0 : static_cast<double>(ts - t0) / static_cast<double>(t1 - t0);
  };
  for (; m.next_sensor_ns <= t1; m.next_sensor_ns += m.sensor.period_ns()) {
    const double al = lerp(m.next_sensor_ns);
    m.wrench_out.push_back(m.sensor.sample((1.0 - al) * a_tot0 + al * a_tot1, m.g_base, m.next_sensor_ns));
  }
  for (; m.next_mocap_ns <= t1; m.next_mocap_ns += m.mocap.period_ns()) {
    const double al = lerp(m.next_mocap_ns);
    std::vector<Vec3> pts(m.points.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
      pts[i] = i < pts0.size() ? Vec3((1.0 - al) * pts0[i] + al * m.points[i]) : m.points[i];
    m.marker_out.push_back(m.mocap.sample(pts, m.cfg.base_in_world, m.next_mocap_ns));
  }
}

std::vector<WrenchSample> World::take_wrench_samples() { return std::exchange(impl_->wrench_out, {}); }
std::vector<MarkerFrame> World::take_marker_frames() { return std::exchange(impl_->marker_out, {}); }
std::vector<Event> World::take_events() { return std::exchange(impl_->events, {}); }

ArmState World::arm_state() const { return impl_->arm.state(); }

GroundTruth World::ground_truth() const {
  const Impl& m = *impl_;
  GroundTruth g;
  g.stamp_ns = m.t_ns;
  g.a_equilibrium = m.a;
  g.contact_wrench = m.contact_wrench;
  g.a = m.a + m.contact_wrench;
  g.b = m.b;
  g.base_in_world = m.cfg.base_in_world;
  g.points = m.points;
  g.stable = m.stable;
  g.in_contact = m.in_contact;
  g.energy = m.energy;
  g.snaps = m.snaps;
  return g;
}

std::int64_t World::time_ns() const { return impl_->t_ns; }
const WorldConfig& World::config() const { return impl_->cfg; }
Vec3 World::gravity_base() const { return impl_->g_base; }

}  // namespace ftwire::sim
