#include "host/runtime/profiler.h"

#include "host/runtime/cl_check.h"

namespace sigcl::cl {

double event_seconds(cl_event event) {
  cl_ulong start = 0, end = 0;
  SIGCL_CL(
      clGetEventProfilingInfo(event, CL_PROFILING_COMMAND_START, sizeof start, &start, nullptr));
  SIGCL_CL(clGetEventProfilingInfo(event, CL_PROFILING_COMMAND_END, sizeof end, &end, nullptr));
  return end > start ? static_cast<double>(end - start) * 1e-9 : 0.0;
}

std::map<std::string, KernelTime> Profiler::totals() const {
  std::map<std::string, KernelTime> out;
  for (const auto& [label, ev] : events_) {
    auto& t = out[label];
    t.seconds += event_seconds(ev);
    t.launches += 1;
  }
  return out;
}

double Profiler::total_seconds() const {
  double s = 0;
  for (const auto& [label, ev] : events_) s += event_seconds(ev);
  return s;
}

void Profiler::clear() {
  for (auto& [label, ev] : events_) clReleaseEvent(ev);
  events_.clear();
}

}  // namespace sigcl::cl
