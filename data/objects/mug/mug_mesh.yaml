# The mug of mug.yaml loaded as a mesh (mug.obj, written by make_mesh.sh from mug.yaml): the same
# solid through the mesh pipeline (docs/graspmap.md, "Any mesh"). The object frame is the mug's:
# origin at the centre of the bottom face, z up the body axis, handle towards +x. The file's two
# parts, body and handle, name the grasp types.
format: garrt-object
version: 1
type: mesh
name: mug 0.3 l (mesh)
mesh: mug.obj
units: m
