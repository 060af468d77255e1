// Typed access to the fields of a JSON header (raw sidecars, store manifests)
// with one-line errors that name the file, the field and what was expected.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "io/volume_info.h"

namespace clvr {

/// Reads and parses the JSON object in file `path` as a stream; throws
/// InputError if the file is missing, unreadable, malformed, or not an object.
/// `callback` (optional) sees each parse event and may drop values, e.g. to
/// process the bricks of a large manifest one by one instead of keeping them.
nlohmann::json readJsonObject(const std::string& path, const nlohmann::json::parser_callback_t& callback = nullptr);

/// Throws InputError naming `what` and the first key of `obj` not in `allowed`,
/// so a misspelt field is reported instead of silently taking its default.
void rejectUnknownFields(const nlohmann::json& obj, std::initializer_list<const char*> allowed,
                         const std::string& what);

/// Field `key` of `obj` as a string; throws InputError naming `what` if absent or not a string.
std::string requireString(const nlohmann::json& obj, const char* key, const std::string& what);
/// Like requireString, but returns `def` when the field is absent.
std::string optionalString(const nlohmann::json& obj, const char* key, const std::string& what,
                           const std::string& def);
/// Field `key` as an integer in [lo, hi]; throws InputError if absent, not an integer or out of range.
int64_t requireInt(const nlohmann::json& obj, const char* key, const std::string& what, int64_t lo,
                   int64_t hi);
/// Like requireInt, but returns `def` when the field is absent.
int64_t optionalInt(const nlohmann::json& obj, const char* key, const std::string& what, int64_t def,
                    int64_t lo, int64_t hi);

/// Reads the grid fields shared by every clvr JSON header: "dims" (3 positive
/// integers, required), "dtype" (required), "spacing" (3 numbers, default 1)
/// and "origin" (3 numbers, default 0). Does not call validateVolumeInfo.
VolumeInfo readGridFields(const nlohmann::json& obj, const std::string& what);

/// readGridFields without "dtype": "dims", "spacing" and "origin" only (the
/// returned dtype is uint8), for headers whose type is a file type.
VolumeInfo readGeometryFields(const nlohmann::json& obj, const std::string& what);

/// A JSON value shortened to one line of at most ~40 characters, for messages.
std::string jsonSnippet(const nlohmann::json& value);

}  // namespace clvr
