# Scene file: see docs/scenes.md. Lengths in metres, angles in degrees, paths relative to this file.
format: garrt-scene
version: 1
name: ur5_env1
description: >-
  env1's table and mug with a UR5-like arm (data/robots/ur5, public DH dimensions, estimated
  collision shapes) standing on the table top, 2 mm above it, 0.45 m from the mug; no other obstacles.
robot:
  urdf: ../robots/ur5/ur5.urdf
  base: { xyz: [0.60, -0.35, 0.402], rpy: [0, 0, 180] }   # facing the table (+x)
  tip: tcp
gripper: { model: ../robots/ur5/gripper.yaml, opening: 0.100 }
start: [0, -90, 90, -90, -90, 0]       # degrees: shoulder pan, shoulder lift, elbow, wrist 1-3
object:
  name: mug
  model: ../objects/mug/mug.yaml
  pose: { xyz: [0.85, 0.0, 0.40], rpy: [0, 0, 90] }   # on the table top, as in env1
  density: ../objects/mug/density.json
  graspmap: ../objects/mug/graspmap.csv
obstacles:
  # The lab table of env1 (top at z = 0.40 m) and its legs.
  - { name: table, box: [0.80, 1.20, 0.04], pose: { xyz: [0.95, 0, 0.38] }, colour: "#d9c49a" }
  - { name: leg1, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg2, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, 0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg3, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg4, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, 0.57, 0.18] }, colour: "#b9a57a" }
