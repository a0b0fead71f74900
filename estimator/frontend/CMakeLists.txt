# gpeio::frontend: event-by-event feature tracking (EKLT-style, hand-written Gauss-Newton),
# Harris detection on intensity frames and the feature manager that gates tracks for the
# back-end. OpenCV stays private (public headers use gpeio::ImageF).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video)
gpeio_add_module(frontend PUBLIC_DEPS gpeio::core PRIVATE_DEPS ${OpenCV_LIBS} Threads::Threads)
if(TARGET gpeio_frontend)
  target_include_directories(gpeio_frontend SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
