#pragma once
// Proves a device works for sigcl: every embedded kernel file builds, and a small kernel's
// result matches the host.
#include <functional>
#include <string>

#include "host/runtime/context.h"

namespace sigcl::cl {

struct SelftestResult {
  int sources_built = 0;
  double max_abs_error = 0;  // of the check kernel against the host
  bool passed = false;
};

// Reports each built file through `progress` (may be empty). Throws ClError on a build failure.
SelftestResult run_selftest(Context& ctx,
                            const std::function<void(const std::string&)>& progress = {});

}  // namespace sigcl::cl
