opnavsim_test(test_sim
  SOURCES test_scenario.cpp test_attitude.cpp test_navigation_config.cpp test_case_studies.cpp
  LIBS opnavsim::sim)
target_include_directories(test_sim PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(test_sim PRIVATE OPNAVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_sim opnavsim)

# Image sets: rendering a few frames of the shipped scenarios (seconds each, release build).
opnavsim_test(test_sim_render
  SOURCES test_image_set.cpp test_scenarios_render.cpp test_closed_loop.cpp test_monte_carlo.cpp
    test_motion_blur.cpp
  LIBS opnavsim::sim PkgConfig::CFITSIO nlohmann_json::nlohmann_json)
target_include_directories(test_sim_render PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(test_sim_render PRIVATE OPNAVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_sim_render opnavsim)
