// Device choice with a simulator installed system-wide: Oclgrind's ICD reports a GPU, yet the
// default (and "gpu"/"cpu") must stay real hardware; the simulator is used only when named.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "host/runtime/device.h"
#include "tests/support.h"

using namespace sigcl;
namespace fs = std::filesystem;

namespace {

cl::DeviceInfo device(int index, const std::string& platform, const std::string& name,
                      cl_device_type type) {
  cl::DeviceInfo d;
  d.index = index;
  d.platform_name = platform;
  d.name = name;
  d.type = type;
  return d;
}

const char* const kOclgrindIcd = "/usr/lib/oclgrind/liboclgrind-rt-icd.so";

}  // namespace

TEST_CASE("device choice: a simulator is never the default, only when named", "[device]") {
  const std::vector<cl::DeviceInfo> cpu_and_sim = {
      device(0, "Oclgrind", "Oclgrind Simulator", CL_DEVICE_TYPE_GPU),
      device(1, "Portable Computing Language", "pthread-cpu", CL_DEVICE_TYPE_CPU)};
  CHECK(cpu_and_sim[0].is_simulator());
  CHECK_FALSE(cpu_and_sim[1].is_simulator());
  CHECK(cl::select_device(cpu_and_sim, "").index == 1);
  CHECK(cl::select_device(cpu_and_sim, "cpu").index == 1);
  CHECK(cl::select_device(cpu_and_sim, "oclgrind").index == 0);
  CHECK(cl::select_device(cpu_and_sim, "0").index == 0);
  // With only the simulator's GPU, "gpu" still finds it (e.g. under the oclgrind launcher).
  CHECK(cl::select_device(cpu_and_sim, "gpu").index == 0);

  const std::vector<cl::DeviceInfo> all = {
      device(0, "Oclgrind", "Oclgrind Simulator", CL_DEVICE_TYPE_GPU),
      device(1, "Portable Computing Language", "pthread-cpu", CL_DEVICE_TYPE_CPU),
      device(2, "NVIDIA CUDA", "NVIDIA H100", CL_DEVICE_TYPE_GPU)};
  CHECK(cl::select_device(all, "").index == 2);
  CHECK(cl::select_device(all, "gpu").index == 2);
  CHECK(cl::select_device(all, "Simulator").index == 0);

  const std::vector<cl::DeviceInfo> only_sim = {
      device(0, "Oclgrind", "Oclgrind Simulator", CL_DEVICE_TYPE_GPU)};
  CHECK(cl::select_device(only_sim, "").index == 0);
}

TEST_CASE("device choice: with Oclgrind's ICD beside PoCL's, sigcl defaults to PoCL",
          "[device][oclgrind]") {
  // A private vendors folder: every system ICD plus Oclgrind's (tools/install-deps.sh installs it).
  REQUIRE(fs::exists(kOclgrindIcd));
  const std::string vendors = test::temp_dir();
  for (const auto& e : fs::directory_iterator("/etc/OpenCL/vendors"))
    fs::copy_file(e.path(), vendors + "/" + e.path().filename().string());
  std::ofstream(vendors + "/oclgrind.icd") << kOclgrindIcd << "\n";
  // SIGCL_DEVICE= : the default rule, whatever the caller's environment names.
  const std::string env = "OCL_ICD_VENDORS=" + vendors + " SIGCL_DEVICE=";
  const auto r = test::run_cli("devices --json", env);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto devices = nlohmann::json::parse(r.output);
  bool sim_listed = false;
  for (const auto& d : devices) sim_listed |= d["simulator"].get<bool>();
  CHECK(sim_listed);
  const auto text = test::run_cli("devices", env);
  INFO(text.output);
  const auto default_at = text.output.find("(default)");
  REQUIRE(default_at != std::string::npos);
  const auto default_line = text.output.substr(
      text.output.rfind('\n', default_at) + 1,
      text.output.find('\n', default_at) - text.output.rfind('\n', default_at) - 1);
  CHECK(default_line.find("Oclgrind") == std::string::npos);
  // Named, the simulator is chosen: selftest runs on it.
  const auto named = test::run_cli("selftest --device oclgrind", env);
  INFO(named.output);
  CHECK(named.exit_code == 0);
  CHECK(named.output.find("Oclgrind") != std::string::npos);
}
