# mimik_muscles: the muscle template, its placement on a head, linear and
# sphincter muscle forces, the jaw rotation, FACS action units and emotions.
add_library(mimik_muscles STATIC
  attached_muscle_force.cpp
  emotion_set.cpp
  facs_table.cpp
  force_length.cpp
  jaw_rotation.cpp
  linear_muscle.cpp
  muscle_force.cpp
  muscle_template.cpp
  place_muscles.cpp
  skin_geometry.cpp
  sphincter_muscle.cpp
  template_frame.cpp
)
target_link_libraries(mimik_muscles PUBLIC mimik_core mimik_surface)
target_compile_options(mimik_muscles PRIVATE ${MIMIK_CXX_WARNINGS})
set_target_properties(mimik_muscles PROPERTIES POSITION_INDEPENDENT_CODE ON)
