# Scene file: see docs/scenes.md. Lengths in metres, angles in degrees, paths relative to this file.
format: garrt-scene
version: 1
name: env2
description: >-
  Composition 2: wooden blocks stand beside the mug, on both sides; the handle (+y) points at one of them.
robot:
  urdf: ../robots/up6/up6.urdf
  base: { xyz: [0, 0, 0], rpy: [0, 0, 0] }
  tip: tcp
gripper: { model: ../robots/up6/gripper.yaml, opening: 0.100 }
start: [0, 0, 0, 0, -90, 0]            # degrees: S, L, U, R, B, T (tool pointing down)
object:
  name: mug
  model: ../objects/mug/mug.yaml
  pose: { xyz: [0.8, -0.1, 0.40], rpy: [0, 0, 90] }   # on the table top
  density: ../objects/mug/density.json
  graspmap: ../objects/mug/graspmap.csv
obstacles:
  # The lab table (top at z = 0.40 m) and its legs.
  - { name: table, box: [0.80, 1.20, 0.04], pose: { xyz: [0.95, 0, 0.38] }, colour: "#d9c49a" }
  - { name: leg1, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg2, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, 0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg3, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg4, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, 0.57, 0.18] }, colour: "#b9a57a" }
  # Wooden blocks beside the mug.
  - { name: block1, box: [0.10, 0.05, 0.20], pose: { xyz: [0.80, -0.20, 0.50] } }
  - { name: block2, box: [0.10, 0.05, 0.20], pose: { xyz: [0.80, 0.04, 0.50] } }
