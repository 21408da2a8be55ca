#include "rhizodem/io/version.h"

#ifndef RHIZODEM_VERSION
#define RHIZODEM_VERSION "0.1.0+unknown"
#endif

namespace rhizodem {
const char* codeVersion() { return RHIZODEM_VERSION; }
}  // namespace rhizodem
