#pragma once
// The geometry of kernels/gemm_tiled.cl: the one owner of its -D values, the bounded search
// space the GEMM tuner tries, and the names a tuning-cache entry stores.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "host/runtime/device.h"

namespace sigcl::ops {

struct GemmTiledConfig {
  int mwg = 64, nwg = 64;      // rows × columns of Y per work-group
  int kwg = 16;                // K step staged per barrier pair
  int mdimc = 16, ndimc = 16;  // work-items along M and N
  int vwk = 1;                 // vector width of the loads along K (1, 2, 4; staged tiles only)
  int stage = 1;               // 1: X and W tiles through local memory, 0: from global

  // The -D options of gemm_tiled.cl.
  std::string options() const;
  // e.g. "64x64x16/16x16/v4/local"; parse_tiled_config reads it back.
  std::string name() const;
  std::array<std::size_t, 3> local() const;  // (ndimc, mdimc, 1)
  std::size_t local_bytes() const;           // the two staged tiles
  // Divisibility rules the kernel's #error enforces.
  bool valid() const;
  bool operator==(const GemmTiledConfig& o) const { return name() == o.name(); }
};

// nullopt when `name` is not one GemmTiledConfig::name writes or its geometry is invalid.
std::optional<GemmTiledConfig> parse_tiled_config(const std::string& name);

// Every configuration of the search space, whatever the device.
const std::vector<GemmTiledConfig>& gemm_tiled_configs();
// The configurations the tuner measures on `device`: a handful (CLBlast-style shapes from
// 32 × 32 to 128 × 128 tiles, 64 or 256 work-items, vector widths 1–4, one without local
// memory), those that fit its work-group, work-item and local-memory limits. The default
// configuration first, when it fits.
std::vector<GemmTiledConfig> gemm_tiled_search_space(const cl::DeviceInfo& device);

}  // namespace sigcl::ops
