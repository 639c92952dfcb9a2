# scene: worlds as triangles in W (SDF worlds, mesh files, the procedural warehouse, office and tunnels). No DDS.
find_package(assimp REQUIRED)
find_package(tinyxml2 REQUIRED)

murmur_add_library(murmur_world_scene ALIAS murmur::world_scene
  SOURCES
    triangle_mesh.cpp
    primitives.cpp
    world.cpp
    mesh_file_loader.cpp
    sdf_world_loader.cpp
    procedural_warehouse.cpp
    procedural_office.cpp
    office_furniture.cpp
    procedural_tunnels.cpp
    tunnel_field.cpp
    surface_nets.cpp
    world_config.cpp
  PUBLIC_LINK murmur::geometry Eigen3::Eigen
  PRIVATE_LINK assimp::assimp tinyxml2::tinyxml2)
