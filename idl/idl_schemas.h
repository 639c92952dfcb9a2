#pragma once

#include <string_view>

namespace murmur {

/// The text of idl/NAME.idl (NAME without the extension, e.g. "map_delta") with the files it
/// includes inlined: one self-contained IDL document, as a recording's "omgidl" schema. Empty
/// for an unknown name.
std::string_view idlSchemaText(std::string_view name);

}  // namespace murmur
