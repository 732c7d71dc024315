# sim: the scenario schema and loader (yaml-cpp), and, as they land, attitude laws, the runner,
# the closed loop, Monte Carlo and reports. It may use ephem and render.
add_library(opnavsim_sim
  attitude.cpp
  checksum.cpp
  frame_generator.cpp
  image_set.cpp
  scenario.cpp
  scenario_attitude.cpp
  scenario_detector.cpp
  table_files.cpp
  yaml_tree.cpp
  camera_file.cpp
  navigation_config.cpp
  filter_config.cpp
  spacecraft_dynamics.cpp
  atomic_file.cpp
  closed_loop.cpp
  monte_carlo.cpp
  limb_reflectance.cpp
)
add_library(opnavsim::sim ALIAS opnavsim_sim)
target_include_directories(opnavsim_sim PUBLIC ${CMAKE_SOURCE_DIR})
find_package(OpenSSL REQUIRED)
target_link_libraries(opnavsim_sim PUBLIC opnavsim::ephem opnavsim::render opnavsim::nav opnavsim::nav_ephem yaml-cpp
  nlohmann_json::nlohmann_json PRIVATE TBB::tbb OpenSSL::Crypto opnavsim_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/nav/CMakeLists.txt)
  add_subdirectory(nav)
endif()
