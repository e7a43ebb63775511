#pragma once
// OpenCL platforms and devices as sigcl sees them, and the rule that picks one.
#include <CL/cl.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sigcl::cl {

struct DeviceInfo {
  int index = 0;  // position across all platforms, as `sigcl devices` lists it
  cl_platform_id platform = nullptr;
  cl_device_id id = nullptr;
  std::string platform_name;
  std::string platform_version;
  std::string name;
  std::string vendor;
  std::string driver_version;
  std::string opencl_c_version;
  cl_device_type type = 0;
  std::uint32_t compute_units = 0;
  std::uint32_t clock_mhz = 0;
  // CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT: 16 on AVX-512, 8 on AVX2.
  std::uint32_t native_float_width = 0;
  std::uint64_t global_mem_bytes = 0;
  std::uint64_t max_alloc_bytes = 0;
  std::uint64_t local_mem_bytes = 0;
  bool local_mem_is_global = false;  // CL_GLOBAL: local memory is emulated (PoCL on CPUs)
  std::size_t max_work_group_size = 0;
  bool fp16 = false;
  bool fp64 = false;

  bool is_cpu() const { return (type & CL_DEVICE_TYPE_CPU) != 0; }
  bool is_gpu() const { return (type & CL_DEVICE_TYPE_GPU) != 0; }
  // A vector register holds a float16 (AVX-512), so the CPU kernels' register tiles are sized
  // for 16-float vectors; otherwise (AVX2: a float16 is two of its 16 registers) they take
  // tiles a quarter the size.
  bool wide_vectors() const { return native_float_width >= 16; }
  // A software simulator (Oclgrind reports itself as a GPU): never a default, only when named.
  bool is_simulator() const;
  std::string type_name() const;
  // Stable across runs of one machine: used to key tuning caches.
  std::string cache_key() const;
};

// Every device of every platform. Throws InputError with install advice when no platform exists.
std::vector<DeviceInfo> list_devices();

// The selection rule: an index, "cpu"/"gpu", or a case-insensitive substring of the device or
// platform name. Empty `spec` means SIGCL_DEVICE, else the first GPU, else the first device,
// simulators (is_simulator) last; "cpu"/"gpu" also prefer real hardware to a simulator.
// Unknown specs throw InputError naming the request and listing what exists.
DeviceInfo select_device(const std::vector<DeviceInfo>& devices, const std::string& spec);
DeviceInfo select_device(const std::string& spec);

// The spec that would be used for an empty --device: the SIGCL_DEVICE value, or "".
std::string device_spec_from_env();

}  // namespace sigcl::cl
