#pragma once
/// @file
/// Reading and writing the density JSON of docs/formats.md ("format": "garrt-density", version 1).
/// Every field is validated on read; an error names the file, the component and the field:
/// "density.json: components[2].orientation.kappa: must be >= 0, got -1".

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "garrt/density/mixture.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"

namespace garrt::density {

/// A density file: the mixture and the free-form "fit" record (sampler settings, diagnostics…).
struct DensityDocument {
  Mixture mixture;
  nlohmann::json fit = nlohmann::json::object();
};

/// Parses a density document from JSON text; `source` names it in error messages.
/// @throws ParseError naming the source, the JSON path and the problem.
DensityDocument parse_density(const std::string& text, const std::string& source);

/// Reads and validates a density file.
/// @throws IoError if it cannot be read, ParseError if it is not a valid density.
DensityDocument read_density(const std::filesystem::path& path);

/// The JSON form of a mixture (and its fit record).
/// @throws InvalidArgument "fit.object: <what>" for a fit.object that is not a name (fit_object_problem).
nlohmann::json to_json(const Mixture& m, const nlohmann::json& fit = nlohmann::json::object());

/// What is wrong with `fit`'s "object" (the name of the object the density was fitted for, which
/// garrt-plan and garrt-view compare with a scene's: a string of one line, no control characters,
/// not empty), or "" when it is absent or a name. Read and written alike.
std::string fit_object_problem(const nlohmann::json& fit);

/// Writes a density file atomically (temporary file, then rename), 2-space indented.
/// @throws IoError if the file cannot be written.
void write_density(const std::filesystem::path& path, const Mixture& m,
                   const nlohmann::json& fit = nlohmann::json::object());

}  // namespace garrt::density
