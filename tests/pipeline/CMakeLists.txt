# The dataset source of core I/O and the live pipeline library, on a short dataset made by
# `gpeio simulate` (hence the dependency on the CLI).
if(TARGET gpeio::pipeline AND TARGET gpeio)
  gpeio_add_test(test_pipeline
    SOURCES pipeline_fixture.cpp test_dataset_source.cpp test_pipeline.cpp
    LIBS gpeio::pipeline
    LABELS pipeline
    TIMEOUT 600)
  add_dependencies(test_pipeline gpeio)
  target_compile_definitions(test_pipeline PRIVATE GPEIO_CLI="$<TARGET_FILE:gpeio>")
endif()
