plan3d_add_module(scene
  SOURCES mesh.cpp scene.cpp builtin_scenes.cpp raycaster.cpp capture.cpp depth_mesh.cpp
  PUBLIC_DEPS plan3d::core embree
  PRIVATE_DEPS assimp::assimp)
