# garrt::view — the 3-D viewer's data (scene, density, map, poses, runs as JSON) and the HTML page.
# The JavaScript bundle itself is built by web/viewer/CMakeLists.txt (garrt_view_bundle).
garrt_module(view
  SOURCES scene_data.cpp object_data.cpp runs_data.cpp html.cpp
  DEPS garrt::scene garrt::density garrt::io nlohmann_json::nlohmann_json)
