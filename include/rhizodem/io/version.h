#pragma once

namespace rhizodem {
// "0.1.0+<git describe>" of the build.
const char* codeVersion();
}  // namespace rhizodem
