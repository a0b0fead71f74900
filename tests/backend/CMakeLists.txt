if(TARGET gpeio::backend)
  gpeio_add_test(test_backend_marginalization SOURCES test_marginalization.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_factors SOURCES test_projection_factors.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_gauge SOURCES test_gauge.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_settings SOURCES test_settings.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_solver_options SOURCES test_solver_options.cpp LIBS gpeio::backend)
  gpeio_add_test(test_backend_estimator SOURCES test_estimator.cpp LIBS gpeio::backend gpeio::pipeline
                 TIMEOUT 300)
endif()
