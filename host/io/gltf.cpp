#include "host/io/gltf.h"

#include <cstring>
#include <sstream>
#include <stdexcept>

#include "host/common/error.h"
#include "host/io/atomic_file.h"
#include "host/motion/rotation.h"

// tinygltf is header-only: this file holds its implementation for the whole program.
#define TINYGLTF_IMPLEMENTATION
#include "host/io/tinygltf_config.h"

namespace sigcl::io {
namespace {

using motion::kJoints;

// Appends `values` to the one buffer as a new view + accessor; returns the accessor index.
int add_accessor(tinygltf::Model& m, const std::vector<float>& values, int type, std::size_t count,
                 bool with_bounds) {
  auto& bytes = m.buffers[0].data;
  const std::size_t offset = bytes.size();  // every view is float data, so 4-aligned
  bytes.resize(offset + values.size() * sizeof(float));
  std::memcpy(bytes.data() + offset, values.data(), values.size() * sizeof(float));
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = values.size() * sizeof(float);
  m.bufferViews.push_back(view);
  tinygltf::Accessor acc;
  acc.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
  acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  acc.count = count;
  acc.type = type;
  if (with_bounds) {  // glTF requires min/max on animation inputs
    const int width = static_cast<int>(values.size() / std::max<std::size_t>(count, 1));
    acc.minValues.assign(width, values.empty() ? 0.0 : 1e300);
    acc.maxValues.assign(width, values.empty() ? 0.0 : -1e300);
    for (std::size_t i = 0; i < values.size(); ++i) {
      acc.minValues[i % width] = std::min(acc.minValues[i % width], double(values[i]));
      acc.maxValues[i % width] = std::max(acc.maxValues[i % width], double(values[i]));
    }
  }
  m.accessors.push_back(acc);
  return static_cast<int>(m.accessors.size()) - 1;
}

void add_channel(tinygltf::Animation& anim, int node, const char* path, int input, int output) {
  tinygltf::AnimationSampler s;
  s.input = input;
  s.output = output;
  s.interpolation = "LINEAR";
  anim.samplers.push_back(s);
  tinygltf::AnimationChannel c;
  c.sampler = static_cast<int>(anim.samplers.size()) - 1;
  c.target_node = node;
  c.target_path = path;
  anim.channels.push_back(c);
}

}  // namespace

std::string format_glb(const motion::RestSkeleton& sk, const motion::PoseTrack& mo, double fps) {
  const auto t_count = static_cast<std::size_t>(mo.n_frames);
  if (t_count < 1 || mo.poses.size() != t_count * motion::kPoseWidth ||
      mo.trans.size() != t_count * 3 || !(fps > 0))
    throw std::invalid_argument("format_glb: expected poses [T>=1,165], trans [T,3], fps > 0");
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "sigcl";
  m.buffers.resize(1);
  const auto& parents = motion::joint_parents();
  for (int j = 0; j < kJoints; ++j) {
    tinygltf::Node n;
    n.name = motion::joint_names()[j];
    const int p = parents[j];
    for (int c = 0; c < 3; ++c)
      n.translation.push_back(sk.joints[j][c] - (p < 0 ? 0 : sk.joints[p][c]));
    for (int k = j + 1; k < kJoints; ++k)
      if (parents[k] == j) n.children.push_back(k);
    m.nodes.push_back(n);
  }
  std::vector<float> inverse_bind;
  for (int j = 0; j < kJoints; ++j) {  // column-major 4x4: identity with translation −rest_j
    const float col[16] = {1,
                           0,
                           0,
                           0,
                           0,
                           1,
                           0,
                           0,
                           0,
                           0,
                           1,
                           0,
                           float(-sk.joints[j][0]),
                           float(-sk.joints[j][1]),
                           float(-sk.joints[j][2]),
                           1};
    inverse_bind.insert(inverse_bind.end(), col, col + 16);
  }
  tinygltf::Skin skin;
  skin.name = "smplx";
  skin.skeleton = 0;
  for (int j = 0; j < kJoints; ++j) skin.joints.push_back(j);
  skin.inverseBindMatrices = add_accessor(m, inverse_bind, TINYGLTF_TYPE_MAT4, kJoints, false);
  m.skins.push_back(skin);

  std::vector<float> times(t_count);
  for (std::size_t t = 0; t < t_count; ++t) times[t] = static_cast<float>(double(t) / fps);
  const int input = add_accessor(m, times, TINYGLTF_TYPE_SCALAR, t_count, true);
  tinygltf::Animation anim;
  anim.name = "sigcl";
  for (int j = 0; j < kJoints; ++j) {
    std::vector<float> quats(4 * t_count);
    motion::Quat prev;
    for (std::size_t t = 0; t < t_count; ++t) {
      const double* a = &mo.poses[t * motion::kPoseWidth + 3 * j];
      motion::Quat q = motion::axis_angle_to_quat({a[0], a[1], a[2]});
      // q and −q are one rotation; keeping the sign of the previous frame makes LINEAR
      // interpolation take the short way.
      if (t > 0 && q.w * prev.w + q.x * prev.x + q.y * prev.y + q.z * prev.z < 0)
        q = {-q.w, -q.x, -q.y, -q.z};
      prev = q;
      const float xyzw[4] = {float(q.x), float(q.y), float(q.z), float(q.w)};  // glTF order
      std::copy(xyzw, xyzw + 4, &quats[4 * t]);
    }
    add_channel(anim, j, "rotation", input,
                add_accessor(m, quats, TINYGLTF_TYPE_VEC4, t_count, false));
  }
  std::vector<float> root(3 * t_count);
  for (std::size_t i = 0; i < root.size(); ++i)
    root[i] = static_cast<float>(sk.joints[0][i % 3] + mo.trans[i]);
  add_channel(anim, 0, "translation", input,
              add_accessor(m, root, TINYGLTF_TYPE_VEC3, t_count, false));
  m.animations.push_back(anim);
  m.buffers[0].name = "motion";

  tinygltf::Scene scene;
  scene.name = "sigcl";
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, out, false, true))
    throw RuntimeError("glTF: tinygltf could not serialise the motion");
  return out.str();
}

void write_glb(const std::string& path, const motion::RestSkeleton& sk, const motion::PoseTrack& mo,
               double fps) {
  write_file_atomic(path, format_glb(sk, mo, fps));
}

}  // namespace sigcl::io
