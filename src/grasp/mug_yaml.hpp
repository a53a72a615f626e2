#pragma once
// Private to garrt::grasp: the mug's object YAML from a document already loaded, so that
// read_object() reads its file once (a pipe or FIFO can be read only once).

#include "garrt/grasp/mug.hpp"
#include "yaml/yaml_reader.hpp"

namespace garrt::grasp::internal {

/// The mug of a loaded object document (read_mug()'s checks and messages).
/// @throws ParseError "<file>:<line>: <field>: <what>".
Mug mug_from_yaml(const garrt::detail::YamlReader& r, const YAML::Node& root);

}  // namespace garrt::grasp::internal
