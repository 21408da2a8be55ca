#pragma once

namespace rhizodem {

// CPU time the calling thread has used [s] (CLOCK_THREAD_CPUTIME_ID): what a
// run's own thread cost, whatever else the machine or the process does.
double threadCpuSeconds();

}  // namespace rhizodem
