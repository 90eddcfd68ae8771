#pragma once
// The text of idl/dds/swarm.idl, the one description of every topic's type, as the build read it.

#include <string_view>

namespace swarm::msg {

std::string_view idl_text();

}  // namespace swarm::msg
