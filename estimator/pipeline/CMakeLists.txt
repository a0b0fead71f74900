# gpeio::pipeline: the live pipeline of `gpeio run` as a library: dataset source -> event
# front-end thread -> observation queue -> back-end drive loop -> estimates to a sink.
if(TARGET gpeio::backend AND TARGET gpeio::frontend)
  gpeio_add_module(pipeline
    PUBLIC_DEPS gpeio::core gpeio::frontend gpeio::backend
    PRIVATE_DEPS Threads::Threads)
endif()
