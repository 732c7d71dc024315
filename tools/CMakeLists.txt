# The opnavsim command-line program: one file per subcommand.
add_executable(opnavsim
  main.cpp
  ephem_command.cpp
  validate_command.cpp
  propagate_command.cpp
  generate_ephemeris_command.cpp
  render_command.cpp
  run_command.cpp
  monte_carlo_command.cpp
  nav_command.cpp
  nav_image_reader.cpp
  initial_conditions_file.cpp
)
target_link_libraries(opnavsim PRIVATE opnavsim::ephem opnavsim::sim opnavsim::nav CLI11::CLI11
  nlohmann_json::nlohmann_json PkgConfig::CFITSIO opencv_imgcodecs opencv_imgproc opnavsim_warnings)
target_compile_definitions(opnavsim PRIVATE OPNAVSIM_VERSION="${PROJECT_VERSION}")

# The reflectance figures in docs/figures (issue 5): run by hand.
if(TARGET opnavsim_render)
  add_executable(make_reflectance_figures make_reflectance_figures.cpp)
  target_link_libraries(make_reflectance_figures PRIVATE opnavsim::render opencv_imgproc
    opencv_imgcodecs opnavsim_warnings)
endif()
