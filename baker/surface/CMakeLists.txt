# mimik_surface: RangeImage -> regular (u, v) triangulation -> adaptive
# (OpenMesh) decimation, and the mesh utilities later stages share.
find_package(OpenMesh REQUIRED)

add_library(mimik_surface STATIC
  back_of_head.cpp
  boundary_vertices.cpp
  closest_point_on_mesh.cpp
  decimate_surface.cpp
  eye_openings.cpp
  lip_contact_cut.cpp
  range_grid.cpp
  regular_mesh.cpp
  smooth_opening_borders.cpp
  surface_importance.cpp
  uv_triangle_quality.cpp
  vertex_adjacency.cpp
  vertex_areas.cpp
  vertex_normals.cpp
)
target_link_libraries(mimik_surface PUBLIC mimik_core PRIVATE OpenMeshCore OpenMeshTools)
# GCC 12 reports a false maybe-uninitialized inside OpenMesh's property containers.
set_source_files_properties(decimate_surface.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
target_compile_options(mimik_surface PRIVATE ${MIMIK_CXX_WARNINGS})
set_target_properties(mimik_surface PROPERTIES POSITION_INDEPENDENT_CODE ON)
