# storesep::panel — CGAL panelling and quality, and the source/doublet panel method.
# CGAL is confined to the few cgal_*.cpp files of this folder (~40 s, ~1.7 GB each).
# Sources are listed in meshing.cmake (import repair, remeshing, quality, VTK) and
# solver.cmake (the panel method); each appends to storesep_panel with target_sources.
storesep_library(panel STATIC
  panel_mesh.cpp
  mid_surface.cpp   # a thin fin's mid-surface sheet (plain Eigen; the mutual mode's fins)
  store_body.cpp)   # a store body's structured panelling conforming to its fin sheets (plain Eigen)
# GCC 12's avx512 -Wmaybe-uninitialized false positive in Eigen's inlined eigen-solver (as
# solver.cmake says for the LU).
set_source_files_properties(mid_surface.cpp store_body.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
target_link_libraries(storesep_panel PUBLIC storesep::geometry storesep::core Eigen3::Eigen)
foreach(part meshing solver)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
# mutual.cmake: the coupled store + aircraft solve (mutual interference, issue 6 item 5).
include(${CMAKE_CURRENT_SOURCE_DIR}/mutual.cmake OPTIONAL)
# The cluster (treecode) far field of the mutual step's coupling blocks (issue 6 item 6):
# plain Eigen + OpenMP over panel/influence; -O3 as coupled_solver.cpp (its hot loops).
target_sources(storesep_panel PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cluster_field.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cluster_field.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-Wno-maybe-uninitialized")
