// Provenance of the outputs: the `git describe --always --dirty` of the source this binary was
// built from (baked in at build time by tools/source_version.cmake; "unknown" without git) and
// the full effective configuration of a run (every back-end and front-end setting, defaults
// included) as JSON, for run.json and the study manifests.
#pragma once

#include <nlohmann/json.hpp>

#if GPEIO_HAVE_BACKEND
#include "gpeio/backend/backend_config.h"
#endif
#if GPEIO_HAVE_FRONTEND
#include "gpeio/frontend/pipeline.h"
#endif

namespace gpeio::tools {

/// `git describe --always --dirty` of the source tree at build time, or "unknown".
const char* sourceVersion();

#if GPEIO_HAVE_BACKEND
/// Every field of the back-end configuration (nested structs as objects, matrices as rows).
nlohmann::json backendConfigJson(const backend::BackendConfig& c);
#endif
#if GPEIO_HAVE_FRONTEND
/// Every field of the front-end pipeline configuration.
nlohmann::json frontendConfigJson(const frontend::PipelineConfig& c);
#endif

}  // namespace gpeio::tools
