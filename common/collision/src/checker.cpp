#include "ftwire/collision/checker.hpp"

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ftwire::collision {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Capsules shorter than this (m) are given this length (FCL's GJK dislikes lz = 0).
constexpr double kMinSegment = 1e-9;

struct Box3 {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
};

Box3 aabb_of(fcl::CollisionObjectd& o) {
  o.computeAABB();
  const auto& a = o.getAABB();
  return {a.min_, a.max_};
}

/// Euclidean distance between two axis-aligned boxes (0 if they overlap): a lower bound of the
/// distance between anything inside them.
double box_distance(const Box3& a, const Box3& b) {
  const Vec3 gap = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(0.0);
  return gap.norm();
}

std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const Obstacle& o) {
  switch (o.type) {
    case ShapeType::kBox:
      return std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z());
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(o.radius, o.length);
    case ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(o.radius);
  }
  return nullptr;
}

fcl::Transform3d to_fcl(const Pose& p) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = p.linear();
  t.translation() = p.translation();
  return t;
}

}  // namespace

struct CollisionChecker::Impl {
  Scene scene;
  CheckerOptions opt;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacles;
  std::vector<Box3> obstacle_box;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> grippers;
  std::vector<Box3> gripper_box;
  std::vector<std::shared_ptr<fcl::Capsuled>> capsules;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> capsule_objs;
  std::vector<Box3> capsule_box;
  std::vector<double> arc;  // arc length (chord sum) at each point, m
  int segments = 0;
  long long calls = 0;

  Impl(const Scene& s, const CheckerOptions& o) : scene(s), opt(o) {
    if (auto err = scene.validate()) throw std::invalid_argument("CollisionChecker: " + *err);
    if (!(opt.radius >= 0.0) || !(opt.margin >= 0.0) || !std::isfinite(opt.radius + opt.margin)) {
      throw std::invalid_argument("CollisionChecker: radius and margin must be finite and >= 0");
    }
    for (const auto& ob : scene.obstacles) {
      obstacles.push_back(std::make_unique<fcl::CollisionObjectd>(make_geometry(ob), to_fcl(ob.pose)));
      obstacle_box.push_back(aabb_of(*obstacles.back()));
    }
    for (const auto& g : scene.grippers) {
      grippers.push_back(
          std::make_unique<fcl::CollisionObjectd>(make_geometry(g.shape), to_fcl(g.shape.pose)));
      gripper_box.push_back(aabb_of(*grippers.back()));
    }
  }

  [[nodiscard]] double inflated() const { return opt.radius + opt.margin; }

  void update(const std::vector<Vec3>& pts, const Pose& tip) {
    const int m = static_cast<int>(pts.size());
    segments = std::max(0, m - 1);
    const double r = inflated();
    while (static_cast<int>(capsules.size()) < segments) {
      capsules.push_back(std::make_shared<fcl::Capsuled>(r, 1.0));
      capsule_objs.push_back(std::make_unique<fcl::CollisionObjectd>(capsules.back()));
    }
    capsule_box.resize(static_cast<std::size_t>(segments));
    arc.assign(static_cast<std::size_t>(m), 0.0);
    const Vec3 ez = Vec3::UnitZ();
    for (int i = 0; i < segments; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Vec3& p0 = pts[k];
      const Vec3& p1 = pts[k + 1];
      const Vec3 d = p1 - p0;
      const double len = d.norm();
      arc[k + 1] = arc[k] + len;
      capsules[k]->radius = r;
      capsules[k]->lz = std::max(len, kMinSegment);
      fcl::Transform3d t = fcl::Transform3d::Identity();
      if (len > kMinSegment) t.linear() = Eigen::Quaterniond::FromTwoVectors(ez, d / len).toRotationMatrix();
      t.translation() = 0.5 * (p0 + p1);
      capsule_objs[k]->setTransform(t);
      capsule_box[k] = {p0.cwiseMin(p1).array() - r, p0.cwiseMax(p1).array() + r};
    }
    for (std::size_t g = 0; g < grippers.size(); ++g) {
      if (scene.grippers[g].attach != Attachment::kTip) continue;
      grippers[g]->setTransform(to_fcl(tip * scene.grippers[g].shape.pose));
      gripper_box[g] = aabb_of(*grippers[g]);
    }
  }

  /// Whether segment i is far enough (in arc length) from gripper g's end to be checked.
  [[nodiscard]] bool segment_checked_against(int i, std::size_t g) const {
    const auto k = static_cast<std::size_t>(i);
    if (scene.grippers[g].attach == Attachment::kBase) return arc[k] >= opt.gripper_exclusion;
    return arc.back() - arc[k + 1] >= opt.gripper_exclusion;
  }

  bool collide(fcl::CollisionObjectd& a, fcl::CollisionObjectd& b) {
    ++calls;
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    fcl::collide(&a, &b, req, res);
    return res.isCollision();
  }

  /// Signed distance (m) with nearest points on a (pa) and b (pb), world frame, and the unit
  /// normal from b towards a. Separated pairs: FCL's distance query (exact for primitives up to
  /// the GJK tolerance). Overlapping pairs: FCL's contacts (penetration depth, contact normal and
  /// point; FCL's signed distance is not reliable for every primitive pair in 0.7).
  double signed_distance(fcl::CollisionObjectd& a, fcl::CollisionObjectd& b, Vec3& pa, Vec3& pb, Vec3& n) {
    ++calls;
    fcl::DistanceRequestd req(true, false, 0.0, 0.0, 1e-8);
    fcl::DistanceResultd res;
    fcl::distance(&a, &b, req, res);
    if (res.min_distance > 0.0) {
      pa = res.nearest_points[0];
      pb = res.nearest_points[1];
      const Vec3 diff = pa - pb;
      n = diff.norm() > 1e-15 ? Vec3(diff.normalized()) : Vec3::UnitZ();
      return res.min_distance;
    }
    ++calls;
    fcl::CollisionRequestd creq(8, true);
    fcl::CollisionResultd cres;
    fcl::collide(&a, &b, creq, cres);
    if (cres.numContacts() == 0) {  // touching within FCL's tolerance
      pa = pb = res.nearest_points[0];
      n = Vec3::UnitZ();
      return 0.0;
    }
    std::size_t deepest = 0;
    for (std::size_t k = 1; k < cres.numContacts(); ++k) {
      if (cres.getContact(k).penetration_depth > cres.getContact(deepest).penetration_depth) deepest = k;
    }
    const auto& c = cres.getContact(deepest);
    // FCL's normal points from a to b; it is zero when a's axis passes through b's centre.
    n = c.normal.norm() > 1e-12 ? Vec3(-c.normal.normalized()) : Vec3::UnitZ();
    pa = pb = c.pos;
    return -c.penetration_depth;
  }

  struct Pair {
    double lower = 0.0;  // lower bound of the surface distance, m
    int segment = -1;    // −1: gripper–obstacle
    int obstacle = -1;   // −1: wire–gripper
    int gripper = -1;
  };

  std::vector<Pair> pairs(double slack) const {
    // slack: only pairs whose lower bound is below it are needed (inf = all).
    std::vector<Pair> out;
    const double m = opt.margin;
    for (int i = 0; i < segments; ++i) {
      const auto& cb = capsule_box[static_cast<std::size_t>(i)];
      for (std::size_t j = 0; j < obstacles.size(); ++j) {
        const double lb = box_distance(cb, obstacle_box[j]) + m;
        if (lb < slack) out.push_back({lb, i, static_cast<int>(j), -1});
      }
      for (std::size_t g = 0; g < grippers.size(); ++g) {
        if (!segment_checked_against(i, g)) continue;
        const double lb = box_distance(cb, gripper_box[g]) + m;
        if (lb < slack) out.push_back({lb, i, -1, static_cast<int>(g)});
      }
    }
    for (std::size_t g = 0; g < grippers.size(); ++g) {
      for (std::size_t j = 0; j < obstacles.size(); ++j) {
        const double lb = box_distance(gripper_box[g], obstacle_box[j]);
        if (lb < slack) out.push_back({lb, -1, static_cast<int>(j), static_cast<int>(g)});
      }
    }
    return out;
  }

  bool any_collision() {
    const double m = opt.margin;
    for (int i = 0; i < segments; ++i) {
      const auto k = static_cast<std::size_t>(i);
      for (std::size_t j = 0; j < obstacles.size(); ++j) {
        if (box_distance(capsule_box[k], obstacle_box[j]) > 0.0) continue;
        if (collide(*capsule_objs[k], *obstacles[j])) return true;
      }
      for (std::size_t g = 0; g < grippers.size(); ++g) {
        if (!segment_checked_against(i, g) || box_distance(capsule_box[k], gripper_box[g]) > 0.0) continue;
        if (collide(*capsule_objs[k], *grippers[g])) return true;
      }
    }
    for (std::size_t g = 0; g < grippers.size(); ++g) {
      for (std::size_t j = 0; j < obstacles.size(); ++j) {
        if (box_distance(gripper_box[g], obstacle_box[j]) > m) continue;
        if (m == 0.0) {
          if (collide(*grippers[g], *obstacles[j])) return true;
        } else {
          Vec3 pa, pb, n;
          if (signed_distance(*grippers[g], *obstacles[j], pa, pb, n) < m) return true;
        }
      }
    }
    return false;
  }

  CheckResult full() {
    CheckResult out;
    out.min_distance = kInf;
    const double m = opt.margin;
    auto ps = pairs(kInf);
    std::sort(ps.begin(), ps.end(), [](const Pair& a, const Pair& b) { return a.lower < b.lower; });
    // Deepest contact per obstacle (index j) and per gripper shape (index nobs + g).
    const std::size_t nobs = obstacles.size();
    std::vector<Contact> deepest(nobs + grippers.size());
    std::vector<bool> hit(deepest.size(), false);
    for (const auto& p : ps) {
      // Pairs left cannot be nearer than the best so far, and cannot collide (their AABBs, inflated
      // capsules included, are apart: lower bound > margin).
      if (p.lower >= out.min_distance && p.lower > m) break;
      Contact c;
      c.obstacle = p.obstacle;
      c.gripper = p.gripper;
      c.segment = p.segment;
      Vec3 pa, pb, n;
      if (p.segment >= 0) {
        auto& cap = *capsule_objs[static_cast<std::size_t>(p.segment)];
        auto& other = p.obstacle >= 0 ? *obstacles[static_cast<std::size_t>(p.obstacle)]
                                      : *grippers[static_cast<std::size_t>(p.gripper)];
        const double d = signed_distance(cap, other, pa, pb, n);
        c.distance = d + m;
        c.point_wire = pa + m * n;  // from the inflated surface back to the wire's surface
      } else {
        c.distance = signed_distance(*grippers[static_cast<std::size_t>(p.gripper)],
                                     *obstacles[static_cast<std::size_t>(p.obstacle)], pa, pb, n);
        c.point_wire = pa;
      }
      c.point_obstacle = pb;
      c.normal = n;
      c.name = p.obstacle >= 0 ? scene.obstacles[static_cast<std::size_t>(p.obstacle)].name
                               : scene.grippers[static_cast<std::size_t>(p.gripper)].shape.name;
      if (c.distance < out.min_distance) {
        out.min_distance = c.distance;
        out.nearest = c;
      }
      if (c.distance < m) {
        const std::size_t slot = p.obstacle >= 0 ? static_cast<std::size_t>(p.obstacle)
                                                 : nobs + static_cast<std::size_t>(p.gripper);
        if (!hit[slot] || c.distance < deepest[slot].distance) deepest[slot] = c;
        hit[slot] = true;
      }
    }
    for (std::size_t s = 0; s < deepest.size(); ++s) {
      if (hit[s]) out.contacts.push_back(deepest[s]);
    }
    out.in_collision = !out.contacts.empty();
    return out;
  }
};

CollisionChecker::CollisionChecker(const Scene& scene, const CheckerOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

bool CollisionChecker::in_collision(const std::vector<Vec3>& points, const Pose& tip) {
  impl_->update(points, tip);
  return impl_->any_collision();
}

CheckResult CollisionChecker::check(const std::vector<Vec3>& points, const Pose& tip) {
  impl_->update(points, tip);
  return impl_->full();
}

double CollisionChecker::min_distance(const std::vector<Vec3>& points, const Pose& tip) {
  return check(points, tip).min_distance;
}

const Scene& CollisionChecker::scene() const { return impl_->scene; }
const CheckerOptions& CollisionChecker::options() const { return impl_->opt; }
long long CollisionChecker::narrowphase_calls() const { return impl_->calls; }

}  // namespace ftwire::collision
