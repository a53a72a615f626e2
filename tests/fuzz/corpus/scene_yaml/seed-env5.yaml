# Scene file: see docs/scenes.md. Lengths in metres, angles in degrees, paths relative to this file.
format: garrt-scene
version: 1
name: env5
description: >-
  Composition 5: very cluttered: blocks in front of, behind and to the right of the mug and a plank over it; only approaches from the handle side (+y) stay open.
robot:
  urdf: ../robots/up6/up6.urdf
  base: { xyz: [0, 0, 0], rpy: [0, 0, 0] }
  tip: tcp
gripper: { model: ../robots/up6/gripper.yaml, opening: 0.100 }
start: [0, 0, 0, 0, -90, 0]            # degrees: S, L, U, R, B, T (tool pointing down)
object:
  name: mug
  model: ../objects/mug/mug.yaml
  pose: { xyz: [0.85, 0.0, 0.40], rpy: [0, 0, 90] }   # on the table top
  density: ../objects/mug/density.json
  graspmap: ../objects/mug/graspmap.csv
obstacles:
  # The lab table (top at z = 0.40 m) and its legs.
  - { name: table, box: [0.80, 1.20, 0.04], pose: { xyz: [0.95, 0, 0.38] }, colour: "#d9c49a" }
  - { name: leg1, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg2, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, 0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg3, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg4, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, 0.57, 0.18] }, colour: "#b9a57a" }
  # Wooden blocks all around the mug but on its handle side, and a plank over it.
  - { name: block1, box: [0.05, 0.26, 0.25], pose: { xyz: [0.76, -0.04, 0.525] } }
  - { name: block2, box: [0.05, 0.26, 0.25], pose: { xyz: [0.94, -0.04, 0.525] } }
  - { name: block3, box: [0.13, 0.05, 0.25], pose: { xyz: [0.85, -0.12, 0.525] } }
  - { name: plank, box: [0.26, 0.30, 0.03], pose: { xyz: [0.85, -0.04, 0.665] } }
