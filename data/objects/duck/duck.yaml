# The COLLADA duck of Debian's assimp-testmodels package (a model nobody here wrote; scripts/install-deps
# installs the package), as a 10 cm toy duck: the file declares centimetres (<unit meter="0.01">), which
# assimp applies, so its duck is read 1.65 m long with its y axis up; scale 0.06 makes it 9.9 cm, and
# a frame puts the object's origin under the duck's middle, on the plane of its lowest vertex, with z
# up (rpy -90 about x turns the file's y into z). A COLLADA file takes no `units` (it is read in metres).
format: garrt-object
version: 1
type: mesh
name: duck (assimp-testmodels Collada/duck.dae, 10 cm)
mesh: /usr/share/assimp/models/Collada/duck.dae
scale: 0.06
frame: { xyz: [0.134, 0.0993, -0.037], rpy: [-90, 0, 0] }
