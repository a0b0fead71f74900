// Fuzz entry points of the two YAML file loaders above the io parsers: the simulator's scene
// loader (gpeio::sim::loadScene) and the Monte-Carlo study loader (tools/harness/src/study_plan.cpp,
// loadStudy + expandStudy). Both read a path, so each input is written to a scratch folder
// that also holds the files a scene may name (see LoaderSandbox). Same contract as
// fuzz_entry.h: std::runtime_error = rejected; anything else, or a broken invariant
// (std::logic_error), is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gpeio::fuzz {

/// Scene input: YAML, plus override lines "#set <key.path>=<value>" (YAML comments, so the
/// file itself still parses) passed as SceneLoadOptions::overrides.
/// Returns 1 if accepted, 0 if rejected (the message in *why). Accepted scenes must survive sceneToYaml + reload.
int runSceneTarget(const std::uint8_t* data, std::size_t size, std::string* why = nullptr);

/// Study input: YAML; scene names resolve in the sandbox's scenes/ folder (scene "basic").
/// Returns 1 if accepted (loaded and expanded), 0 if rejected (the message in *why).
int runStudyTarget(const std::uint8_t* data, std::size_t size, std::string* why = nullptr);

}  // namespace gpeio::fuzz
