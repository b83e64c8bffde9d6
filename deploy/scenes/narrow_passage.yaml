# Narrow passage (thesis demo): the wire must pass between two posts whose facing surfaces are
# 50 mm apart. Frame: the base gripper's wire frame (origin at the wire's base point, x along the
# wire's tangent at the base), metres and radians.
#
# Posts: boxes 40 mm (x) x 100 mm (y) x 300 mm (z) centred at x = 0.35 m, y = +-0.075 m, so the
# gap is y in [-0.025, 0.025] for z in [-0.15, 0.15]. With the wire radius 1 mm and the 5 mm
# planning margin, the wire's centreline must cross x = 0.35 m within |y| < 19 mm.
name: narrow_passage
obstacles:
  - {name: post_left, type: box, size: [0.04, 0.10, 0.30], position: [0.35, 0.075, 0.0]}
  - {name: post_right, type: box, size: [0.04, 0.10, 0.30], position: [0.35, -0.075, 0.0]}
# Planning problem (read by ftwire::planning::load_problem; ignored by the scene loader).
problem:
  # Nitinol 2 mm preset: c = (c1, c2, c3) N m^2, L m, radius m.
  wire: {c: [0.042, 0.055, 0.055], L: 0.82, radius: 0.001}
  # Wrenches in normalised coordinates a_hat = (tau L/c2, f L^2/c2) (rod/metric.hpp).
  # start: pure bending moment tau3 = 2.5 c2/L = 0.1677 N m: a planar arc of radius 0.328 m
  #   curling to +y, entirely before the posts (x <= 0.328 m).
  # goal: pure bending moment tau2 = -1.0 c2/L: a planar arc in the x-z plane (y = 0, the middle
  #   of the gap) of curvature 1.22 1/m bending up, z = 75 mm at x = 0.35 m (the posts reach
  #   z = 150 mm), the tip beyond the posts. Its chord, 0.786 m, is within the arm's reach
  #   (0.98 L = 0.804 m); a straighter goal would be out of reach and near the singular set.
  # The straight line in A between them tilts the bending plane from x-y to x-z; its arcs with
  # |tau2| < ~0.6 cross x = 0.35 m at y > 0.025 m, through post_left, so it collides; a valid
  # path must lift the wire out of the plane before it reaches the posts.
  start_hat: [0.0, 0.0, 2.5, 0.0, 0.0, 0.0]
  goal_hat: [0.0, -1.0, 0.0, 0.0, 0.0, 0.0]
  margin: 0.005
  # Second gripper's wire-frame origin within the arm's reach of the base point: 0.98 L.
  workspace: {type: sphere, centre: [0.0, 0.0, 0.0], radius: 0.8036}
