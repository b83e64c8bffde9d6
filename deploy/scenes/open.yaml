# Open scene: one obstacle well away from the wire (a 0.2 m ball 0.5 m below the base), same
# start and goal as narrow_passage.yaml. Frame: base gripper's wire frame, m, rad.
name: open
obstacles:
  - {name: ball, type: sphere, radius: 0.2, position: [0.4, 0.0, -0.7]}
problem:
  wire: {c: [0.042, 0.055, 0.055], L: 0.82, radius: 0.001}
  # See narrow_passage.yaml: normalised wrenches a_hat = (tau L/c2, f L^2/c2).
  start_hat: [0.0, 0.0, 2.5, 0.0, 0.0, 0.0]
  goal_hat: [0.0, -1.0, 0.0, 0.0, 0.0, 0.0]
  margin: 0.005
  workspace: {type: sphere, centre: [0.0, 0.0, 0.0], radius: 0.8036}  # the arm's reach, 0.98 L
