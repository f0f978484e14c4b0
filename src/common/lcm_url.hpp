#pragma once
// The LCM URL every process uses. The default never leaves the machine (ttl=0); LCM_DEFAULT_URL
// (LCM's own variable) overrides it, and a --lcm-url flag overrides both.
#include <string>

namespace botlab {

inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

// flag_value: the --lcm-url flag, empty when not given.
std::string resolve_lcm_url(const std::string& flag_value = "");

}  // namespace botlab
