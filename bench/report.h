#pragma once
// `sigcl bench` output: the JSON document (format sigcl-bench-1, docs/bench.md) and the table.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "bench/measure.h"

namespace sigcl::bench {

nlohmann::json to_json(const BenchReport& report);
void print_report(const BenchReport& report, std::FILE* out);

}  // namespace sigcl::bench
