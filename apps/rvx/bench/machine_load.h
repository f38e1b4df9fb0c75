#pragma once
// What the benches print beside their times on a shared machine: the load average, and the
// calling thread's CPU time (at load 15 on 2 cores a wall time is mostly the wait for a core; the
// thread's CPU time is not).
#include <string>

namespace rvx {

// /proc/loadavg's 1, 5 and 15 minute averages, "2.10 3.40 5.00".
std::string load_average();
double thread_cpu_ms();

}  // namespace rvx
