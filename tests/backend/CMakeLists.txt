if(TARGET gpeio::backend)
  gpeio_add_test(test_backend_marginalization SOURCES test_marginalization.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_factors SOURCES test_projection_factors.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_gauge SOURCES test_gauge.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_settings SOURCES test_settings.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_solver_options SOURCES test_solver_options.cpp LIBS gpeio::backend)
  # The back-end's private classes (initializer.h, marginalization_policy.h, silent_ids.h) are
  # tested on their own.
  gpeio_add_test(test_backend_initializer SOURCES test_initializer.cpp LIBS gpeio::backend)
  target_include_directories(test_backend_initializer PRIVATE ${PROJECT_SOURCE_DIR}/estimator/backend/src)
  gpeio_add_test(test_backend_marginalization_policy SOURCES test_marginalization_policy.cpp
                 LIBS gpeio::backend)
  target_include_directories(test_backend_marginalization_policy
                             PRIVATE ${PROJECT_SOURCE_DIR}/estimator/backend/src)
  gpeio_add_test(test_backend_silent_ids SOURCES test_silent_ids.cpp LIBS gpeio::backend)
  target_include_directories(test_backend_silent_ids PRIVATE ${PROJECT_SOURCE_DIR}/estimator/backend/src)
  gpeio_add_test(test_backend_estimator SOURCES test_estimator.cpp LIBS gpeio::backend gpeio::pipeline
                 TIMEOUT 300)
endif()
