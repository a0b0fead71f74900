# Renderer (render helper): projection, distortion remap, depth, float readback, determinism,
# mipmapping, asset loading and procedural textures. The white-box camera test includes the
# private header simulator/src/render_camera.h.
if(TARGET gpeio::simulator)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)  # tests write texture files
  gpeio_add_test(test_sim_render
    SOURCES test_render_camera.cpp test_render_geometry.cpp test_render_images.cpp
            test_render_assets.cpp test_render_nearest.cpp test_render_cpu_planar.cpp
            test_render_planar_sampler.cpp
    LIBS gpeio::simulator ${OpenCV_LIBS}
    LABELS simulator
    TIMEOUT 120)
  target_include_directories(test_sim_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../simulator/src)
  # Manual benchmark (not a test): ./bench_sim_render prints ms/frame for the asset scenes.
  add_executable(bench_sim_render bench_sim_render.cpp)
  target_link_libraries(bench_sim_render PRIVATE gpeio::simulator gpeio_test_support gpeio_warnings)
endif()
