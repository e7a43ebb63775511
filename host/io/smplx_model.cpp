#include "host/io/smplx_model.h"

#include <cmath>
#include <vector>

#include "host/io/input_file.h"
#include "host/io/npz.h"

namespace sigcl::io {
namespace {

constexpr std::size_t kMaxModelVertices = 1 << 20;

}  // namespace

motion::RestSkeleton rest_skeleton_from_smplx_model(std::string bytes, const std::string& origin) {
  const NpzReader npz = NpzReader::from_bytes(std::move(bytes), origin);
  const NpyArray vt = npz.get("v_template");
  if (vt.shape.size() != 2 || vt.shape[1] != 3 || vt.shape[0] == 0 ||
      vt.shape[0] > kMaxModelVertices)
    fail_input(vt.origin, "expected [V, 3] vertices, got shape " + vt.shape_text());
  const std::size_t n_vertices = vt.shape[0];
  const NpyArray jr = npz.get("J_regressor");
  if (jr.shape.size() != 2 || jr.shape[0] < static_cast<std::size_t>(motion::kJoints) ||
      jr.shape[1] != n_vertices)
    fail_input(jr.origin, "expected [>=55, " + std::to_string(n_vertices) +
                              "] (a dense joint regressor over " +
                              "v_template's vertices), got shape " + jr.shape_text());
  const std::vector<double> v = vt.as_float64();
  const std::vector<double> w = jr.as_float64();
  motion::RestSkeleton sk;
  sk.source = origin + " (J_regressor . v_template)";
  for (int j = 0; j < motion::kJoints; ++j) {
    motion::Vec3 p{0, 0, 0};
    for (std::size_t k = 0; k < n_vertices; ++k) {
      const double wk = w[static_cast<std::size_t>(j) * n_vertices + k];
      if (wk == 0) continue;
      for (int c = 0; c < 3; ++c) p[c] += wk * v[3 * k + c];
    }
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(p[c]))
        fail_input(origin, std::string("joint ") + motion::joint_names()[j] + " is not finite");
    sk.joints[j] = p;
  }
  return sk;
}

motion::RestSkeleton load_smplx_model_skeleton(const std::string& path) {
  return rest_skeleton_from_smplx_model(read_input_file(path), path);
}

}  // namespace sigcl::io
