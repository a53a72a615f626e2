# The COLLADA duck of Debian's assimp-testmodels package (a model nobody here wrote; scripts/install-deps
# installs the package), as a 10 cm toy duck: the file's duck is 1.65 units long with its y axis up,
# so units cm with scale 6, and a frame that puts the object's origin under the duck's middle, on the
# plane of its lowest vertex, with z up (rpy -90 about x turns the file's y into z).
format: garrt-object
version: 1
type: mesh
name: duck (assimp-testmodels Collada/duck.dae, 10 cm)
mesh: /usr/share/assimp/models/Collada/duck.dae
units: cm
scale: 6
frame: { xyz: [0.134, 0.0993, -0.037], rpy: [-90, 0, 0] }
