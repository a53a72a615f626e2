# Scene file: see docs/scenes.md. Lengths in metres, angles in degrees, paths relative to this file.
format: garrt-scene
version: 1
name: duck1
description: >-
  The lab cell with an object nobody here wrote: the COLLADA duck of Debian's assimp-testmodels
  (data/objects/duck, 10 cm long) on the table, turned 45 degrees, a 6 x 6 x 20 cm block beside it.
robot:
  urdf: ../robots/up6/up6.urdf
  base: { xyz: [0, 0, 0], rpy: [0, 0, 0] }
  tip: tcp
gripper: { model: ../robots/up6/gripper.yaml, opening: 0.100 }
start: [0, 0, 0, 0, -90, 0]            # degrees: S, L, U, R, B, T (tool pointing down)
object:
  name: duck
  model: ../objects/duck/duck.yaml
  pose: { xyz: [0.85, 0.0, 0.40], rpy: [0, 0, 45] }   # on the table top, turned 45 degrees
  density: ../objects/duck/density.json
  graspmap: ../objects/duck/graspmap.csv
obstacles:
  # The lab table (top at z = 0.40 m) and its legs.
  - { name: table, box: [0.80, 1.20, 0.04], pose: { xyz: [0.95, 0, 0.38] }, colour: "#d9c49a" }
  - { name: leg1, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg2, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, 0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg3, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg4, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, 0.57, 0.18] }, colour: "#b9a57a" }
  # A block beside the duck, on its -y side.
  - { name: block, box: [0.06, 0.06, 0.20], pose: { xyz: [0.85, -0.15, 0.50] }, colour: "#8080a0" }
