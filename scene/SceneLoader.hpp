#pragma once
// Scene files (docs/scenes.md) -> validated SceneSpec. Every variant is resolved (RFC 7386 merge
// patch of the scene without "variants") and validated before anything is returned, so a bad scene
// is rejected before any run starts or any file is written. All errors are SceneError.
#include "scene/Scene.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace fracviz {

// Reads and parses `file`. Messages start with the file name as given:
// `scenes/x.json: particles[1].radius: must be > 0, got -0.003`.
SceneSpec loadScene(const std::filesystem::path& file);

// The largest scene file read (docs/scenes.md): a scene of a million spheres is about 150 MB, and a
// path such as /dev/zero or a file of gigabytes must be refused, not read until memory runs out.
inline constexpr std::uintmax_t maxSceneFileBytes = std::uintmax_t{256} << 20;

// The content of `file` (loadScene's first half: a checkpoint keeps the text it ran). SceneError
// if it is missing, a directory, unreadable (with the system's reason) or larger than
// maxSceneFileBytes (checked before reading where the size is known, else while reading).
std::string readSceneText(const std::filesystem::path& file);

// Parses `text` as a scene file's content (JSON, duplicate keys rejected) and validates it: what
// loadScene does once it has read the file. Messages start with `sourceName: ` unless it is empty.
SceneSpec parseSceneText(const std::string& text, std::string sourceName);

// Validates an already parsed document. Messages start with `sourceName: ` unless it is empty;
// an error inside a variant is prefixed `variants[3] (a=1.1): `.
SceneSpec parseScene(nlohmann::json document, std::string sourceName);

}  // namespace fracviz
