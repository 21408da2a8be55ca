#include "rhizodem/io/version.h"

#include "rhizodem_version.h"  // generated at build time by cmake/version.cmake

namespace rhizodem {
const char* codeVersion() { return RHIZODEM_VERSION; }
}  // namespace rhizodem
