#pragma once
// Collects the events of launched kernels and, after the queue drains, sums their device time
// per label (OpenCL profiling counters; the queue must be created with profiling on).
#include <CL/cl.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sigcl::cl {

struct KernelTime {
  double seconds = 0;
  long launches = 0;
};

class Profiler {
 public:
  Profiler() = default;
  ~Profiler() { clear(); }
  Profiler(const Profiler&) = delete;
  Profiler& operator=(const Profiler&) = delete;

  // Takes ownership of `event`.
  void record(const std::string& label, cl_event event) { events_.emplace_back(label, event); }
  // Call after clFinish: per-label device seconds and launch counts, summed over all events.
  std::map<std::string, KernelTime> totals() const;
  double total_seconds() const;
  void clear();

 private:
  std::vector<std::pair<std::string, cl_event>> events_;
};

// Device seconds between an event's start and end (profiling must be on).
double event_seconds(cl_event event);

}  // namespace sigcl::cl
