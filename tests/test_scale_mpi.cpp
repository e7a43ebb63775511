// `mpirun -np 2 sigcl generate --manifest`: the ranks' outputs are the single-process bytes, rank
// 0 writes one run summary, a rank that fails leaves the other's outputs and the summary names
// what is missing, and --resume then makes only that. A hidden case: tests/CMakeLists.txt
// registers it (with SIGCL_MPIEXEC) when the build found MPI.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;
namespace fs = std::filesystem;

namespace {

const std::string kModel = test::source_path("tests/data/tiny.onnx");
const std::string kDemo = test::source_path("demo");
constexpr int kUtterances = 5;

std::string generate_args(const std::string& manifest, const std::string& out) {
  return std::string(SIGCL_CLI) + " generate --quiet --model " + kModel +
         " --steps 2 --eta 0.5 --manifest " + manifest + " --out-dir " + out;
}

// mpirun as root (CI) needs both confirmations; --oversubscribe: more ranks than cores is fine.
std::string mpirun() {
  const char* exe = std::getenv("SIGCL_MPIEXEC");
  INFO("SIGCL_MPIEXEC names mpirun; tests/CMakeLists.txt sets it");
  REQUIRE(exe != nullptr);
  return std::string(
             "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
             "SIGCL_GEMM_VARIANT=cpu ") +
         exe + " --oversubscribe";
}

void check_same(const std::string& a, const std::string& b, const std::vector<int>& which) {
  for (int i : which)
    for (const char* ext : {".npz", ".bvh"}) {
      const std::string name = "u" + std::to_string(i) + ext;
      INFO(name);
      REQUIRE(fs::exists(b + "/" + name));
      CHECK(test::read_bytes(a + "/" + name) == test::read_bytes(b + "/" + name));
    }
}

}  // namespace

TEST_CASE(
    "mpi: two ranks write the single-process bytes, one summary, and name a dead rank's utterances",
    "[.mpi]") {
  const std::string dir = test::temp_dir();
  {
    std::ofstream m(dir + "/list.jsonl");
    for (int i = 0; i < kUtterances; ++i)
      m << "{\"audio\": \"" << kDemo << "/speech.wav\", \"words\": \"" << kDemo
        << "/speech.TextGrid\", \"name\": \"u" << i << "\", \"bvh\": true}\n";
  }
  const std::string manifest = dir + "/list.jsonl";
  const auto single =
      test::run_command("env SIGCL_GEMM_VARIANT=cpu " + generate_args(manifest, dir + "/single"));
  INFO(single.output);
  REQUIRE(single.exit_code == 0);

  // A nested --out-dir that does not exist: both ranks create it.
  const std::string out = dir + "/mpi/a/b";
  const auto ranks = test::run_command(mpirun() + " -np 2 " + generate_args(manifest, out));
  INFO(ranks.output);
  REQUIRE(ranks.exit_code == 0);
  check_same(dir + "/single", out, {0, 1, 2, 3, 4});
  const auto summary = nlohmann::json::parse(test::read_bytes(out + "/run_summary.json"));
  REQUIRE(summary["processes"].size() == 2);
  CHECK(summary["processes"][1]["shard"] == "1/2");
  CHECK(summary["written"] == kUtterances);
  CHECK(summary["missing"].empty());
  for (const auto& e : summary["utterances"]) CHECK(e["status"] == "written");

  // Rank 1's only device fails as it starts: rank 0's utterances (even positions) are written,
  // the summary names rank 1's as missing, the job fails.
  const std::string broken = dir + "/broken";
  const auto dead = test::run_command(mpirun() + " -np 1 " + generate_args(manifest, broken) +
                                      " : -np 1 env SIGCL_FAULT_DEVICE=0:build " +
                                      generate_args(manifest, broken));
  INFO(dead.output);
  CHECK(dead.exit_code != 0);
  check_same(dir + "/single", broken, {0, 2, 4});
  CHECK_FALSE(fs::exists(broken + "/u1.npz"));
  const auto partial = nlohmann::json::parse(test::read_bytes(broken + "/run_summary.json"));
  CHECK(partial["missing"] == nlohmann::json{broken + "/u1.npz", broken + "/u3.npz"});
  CHECK_THAT(partial["processes"][1]["error"].get<std::string>(),
             Catch::Contains("injected fault"));

  // --resume: only the missing ones are made, with the same bytes.
  const auto resumed =
      test::run_command(mpirun() + " -np 2 " + generate_args(manifest, broken) + " --resume");
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  const auto after = nlohmann::json::parse(test::read_bytes(broken + "/run_summary.json"));
  CHECK(after["written"] == 2);
  CHECK(after["skipped"] == 3);
  CHECK(after["missing"].empty());
  check_same(dir + "/single", broken, {0, 1, 2, 3, 4});
}
