# libtiff reads the 9-sample LROC WAC Hapke parameter map (tests/support/wac_hapke_map.hpp).
find_package(TIFF REQUIRED)
opnavsim_test(test_reflectance
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_h_function.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_hapke_kernel.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_hapke_model.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_photometric_laws.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_reflectance_models.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_reflectance_render.cpp
  LIBS opnavsim::render yaml-cpp TIFF::TIFF)
target_include_directories(test_reflectance PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(test_reflectance PRIVATE OPNAVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
