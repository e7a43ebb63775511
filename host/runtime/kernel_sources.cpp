#include "host/runtime/kernel_sources.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "host/common/error.h"

namespace sigcl::cl {

std::vector<std::string> kernel_source_names() {
  std::vector<std::string> names;
  for (const auto& s : embedded_sources()) names.emplace_back(s.name);
  std::sort(names.begin(), names.end());
  return names;
}

std::string kernel_source(const std::string& name) {
  if (const char* dir = std::getenv("SIGCL_KERNEL_DIR"); dir && *dir) {
    const std::string path = std::string(dir) + "/" + name;
    std::ifstream f(path, std::ios::binary);
    if (!f) throw RuntimeError("SIGCL_KERNEL_DIR is set but " + path + " cannot be read");
    std::ostringstream text;
    text << f.rdbuf();
    return text.str();
  }
  for (const auto& s : embedded_sources())
    if (name == s.name) return std::string(s.text, s.size);
  throw RuntimeError("no kernel source named '" + name + "' is embedded in this build");
}

namespace {

void visit(const std::string& name, std::vector<std::string>& order,
           std::vector<std::string>& stack) {
  if (std::find(order.begin(), order.end(), name) != order.end()) return;
  if (std::find(stack.begin(), stack.end(), name) != stack.end())
    throw RuntimeError("kernel sources require each other in a cycle through " + name);
  stack.push_back(name);
  std::istringstream text(kernel_source(name));
  const std::string marker = "// @requires";
  for (std::string line; std::getline(text, line);) {
    if (line.rfind(marker, 0) != 0) continue;
    std::istringstream deps(line.substr(marker.size()));
    for (std::string dep; deps >> dep;) visit(dep, order, stack);
  }
  stack.pop_back();
  order.push_back(name);
}

}  // namespace

std::vector<std::string> with_requirements(const std::string& name) {
  std::vector<std::string> order, stack;
  visit(name, order, stack);
  return order;
}

}  // namespace sigcl::cl
