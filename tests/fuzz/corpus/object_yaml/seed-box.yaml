# A 50 x 70 x 150 mm box (box.stl, written by make_box.sh), the mesh pipeline's first object
# beside the mug (README, "A new object"). The STL is in millimetres, centred on its middle; the
# object frame puts the origin at the centre of the bottom face (z up), as the mug's.
format: garrt-object
version: 1
type: mesh
name: box 50 x 70 x 150 mm
mesh: box.stl
units: mm
frame: { xyz: [0, 0, -75] }
