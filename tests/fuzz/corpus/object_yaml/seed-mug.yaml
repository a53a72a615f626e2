# The mug of the thesis's experiments (thesis §4.3.1, Figure 4.2), as a parametric solid.
# Dimensions are those of a standard 0.3 l mug (our estimate; the thesis's figure with the real
# dimensions is not in the text available to us). See docs/scenes.md and include/garrt/grasp/mug.hpp.
# Object frame: origin at the centre of the bottom face, z up the body axis, handle towards +x.
format: garrt-object
version: 1
type: mug
name: mug 0.3 l
units: m
body:
  outer_radius: 0.041   # outer diameter 82 mm
  height: 0.095         # 95 mm
  wall: 0.004           # 4 mm side wall
  bottom: 0.006         # 6 mm bottom
handle:                 # a tube around an arc in the x-z plane; its ends are buried in the wall
  centre: [0.039, 0.050]  # arc centre (x, z): 2 mm inside the outer wall, mid-height
  major_radius: 0.030     # arc radius: the handle spans z = 20..80 mm and reaches 33 mm out
  tube_radius: 0.005      # a 10 mm thick handle
mesh:                   # tessellation for collision checking and pictures
  body_segments: 64
  handle_segments: 24
  tube_segments: 12
