# render: camera models, shapes, reflectance, radiometry, the Embree ray caster and frame truth;
# the detector chain, star field, PSF/optics and image writers. It knows nothing of time or
# orbits (../shared/DESIGN.md) and must not depend on ephem.

# The camera model on its own: the navigation pipeline links it and nothing else of render.
add_library(opnavsim_camera_model camera_model.cpp)
add_library(opnavsim::camera_model ALIAS opnavsim_camera_model)
target_include_directories(opnavsim_camera_model PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(opnavsim_camera_model PUBLIC opnavsim_common Eigen3::Eigen
  PRIVATE opnavsim_warnings)

add_library(opnavsim_render
  detector_chain.cpp
  detector_presets.cpp
  detector_stages.cpp
  exposure.cpp
  hapke_model.cpp
  hapke_kernel.cpp
  fits_file.cpp
  image_writers.cpp
  psf.cpp
  radiometry.cpp
  ray_caster.cpp
  scene_motion.cpp
  reflectance.cpp
  reflectance_models.cpp
  shapes.cpp
  star_catalog.cpp
  star_field.cpp
  terrain.cpp
  truth.cpp
)
add_library(opnavsim::render ALIAS opnavsim_render)
target_include_directories(opnavsim_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(opnavsim_render
  PUBLIC opnavsim_camera_model opnavsim_common Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE embree TBB::tbb assimp::assimp PkgConfig::CFITSIO PkgConfig::ERFA opnavsim_warnings)
target_include_directories(opnavsim_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
