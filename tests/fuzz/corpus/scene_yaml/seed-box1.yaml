# Scene file: see docs/scenes.md. Lengths in metres, angles in degrees, paths relative to this file.
format: garrt-scene
version: 1
name: box1
description: >-
  The lab cell with a mesh object and a mesh obstacle: the 50 x 70 x 150 mm box (data/objects/box,
  an STL in mm) stands on the table, a post (meshes/post.stl, in mm) beside it on its +y side.
robot:
  urdf: ../robots/up6/up6.urdf
  base: { xyz: [0, 0, 0], rpy: [0, 0, 0] }
  tip: tcp
gripper: { model: ../robots/up6/gripper.yaml, opening: 0.100 }
start: [0, 0, 0, 0, -90, 0]            # degrees: S, L, U, R, B, T (tool pointing down)
object:
  name: box
  model: ../objects/box/box.yaml
  pose: { xyz: [0.85, 0.0, 0.40], rpy: [0, 0, 30] }   # on the table top, turned 30 degrees
  density: ../objects/box/density.json
  graspmap: ../objects/box/graspmap.csv
obstacles:
  # The lab table (top at z = 0.40 m) and its legs.
  - { name: table, box: [0.80, 1.20, 0.04], pose: { xyz: [0.95, 0, 0.38] }, colour: "#d9c49a" }
  - { name: leg1, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg2, box: [0.05, 0.05, 0.36], pose: { xyz: [0.58, 0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg3, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, -0.57, 0.18] }, colour: "#b9a57a" }
  - { name: leg4, box: [0.05, 0.05, 0.36], pose: { xyz: [1.32, 0.57, 0.18] }, colour: "#b9a57a" }
  # A post beside the box, a mesh in millimetres (32-gon prism about its z, centred on its pose).
  - { name: post, mesh: meshes/post.stl, units: mm, pose: { xyz: [0.85, 0.16, 0.55] }, colour: "#8080a0" }
