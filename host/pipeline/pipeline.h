#pragma once
// The C++ API of sigcl: a pipeline built from a model and a device that turns a batch of
// requests (conditions, gesture tags and clips, steps, η, seed, JMI mode) into motions. All
// windows of all utterances of a request run as one device batch (Double-Take) when they fit
// the device's memory; otherwise as several batches of whole utterances, with the same result
// (host/pipeline/device_memory.h), and an utterance too big alone is refused before any work.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "host/jmi/plan.h"
#include "host/model/denoiser.h"
#include "host/sampler/sampler.h"

namespace sigcl::pipeline {

using sampler::JmiMode;

// One gesture clip of a request (docs/design.md#jmi), already at 30 FPS.
struct Gesture {
  std::string name;
  int frames = 0;                  // N_m
  std::vector<float> rot6d;        // [N_m, 6J] raw (un-normalised) rot6d
  std::vector<std::uint8_t> mask;  // [J] active joints (computed or manual), 0/1
};

// A gesture placed on a word [start, end] (seconds); a tag given by a time has start = end.
struct GestureTag {
  int gesture = 0;  // index into Request::gestures
  double start = 0, end = 0;
};

struct Utterance {
  int frames = 0;                       // L
  std::vector<float> audio;             // at the model's rate; past its end: silence
  std::vector<std::int32_t> tokens;     // [L] frame tokens (PAD past the end)
  std::vector<float> global_embedding;  // [d_global], or empty for zeros
  std::uint32_t id = 0;                 // the noise key's utterance word
  std::vector<GestureTag> tags;
  std::string name;  // for messages (e.g. its audio file); optional
};

struct Request {
  std::vector<Utterance> utterances;
  std::vector<Gesture> gestures;
  int steps = sampler::kDefaultSteps;  // K
  double eta = 0;
  std::uint64_t seed = 0;
  JmiMode mode = JmiMode::jmi;
  float lambda = jmi::kDefaultLambda;  // λ_inj
  int blend = jmi::kDefaultBlend;      // B_blend
};

struct Timings {
  double prepare_seconds = 0;    // host windows, uploads, JMI plan
  double condition_seconds = 0;  // audio encoder, embeddings, FiLM, timestep embeddings
  double sample_seconds = 0;     // every DDIM iteration
  double readback_seconds = 0;   // the one copy back, unfold, denormalise
  double total() const {
    return prepare_seconds + condition_seconds + sample_seconds + readback_seconds;
  }
};

struct UtteranceResult {
  std::vector<float> normalized;  // [L, C], the final sample in model units
  std::vector<float> motion;      // [L, C], denormalised: x·std + mean
  // This utterance's injections in application order (the request's records, placed once);
  // Injection::tag is the tag's index in Utterance::tags.
  std::vector<jmi::Injection> injections;
};

struct Result {
  std::vector<UtteranceResult> utterances;
  sampler::WindowPlan plan;    // which window of which utterance each batch entry is
  std::vector<float> windows;  // [B, W, C] the final sample of every window, normalised
  int windows_count = 0;       // B, every window of the request
  int device_batches = 1;      // batches of whole utterances the windows ran in (memory)
  std::uint64_t device_peak_bytes =
      0;  // planned device memory of the largest batch, weights included
  int steps = 0;
  Timings timings;
};

class Pipeline {
 public:
  Pipeline(cl::Context& ctx, const model_io::Model& model);

  // Throws InputError for requests that do not fit the model (naming the field).
  // `progress(done, total)` reports DDIM iterations as the device completes them.
  // `progress(done, total)` counts the iterations of every device batch together. The device
  // memory plan (device_memory.h) is made before any device work: cl::DeviceMemoryError when the
  // weights or one utterance alone cannot fit.
  Result run(const Request& request, const std::function<void(int, int)>& progress = {}) const;

  const model::Denoiser& denoiser() const { return denoiser_; }
  const model_io::Config& config() const { return denoiser_.config(); }
  const std::vector<float>& motion_mean() const { return mean_; }
  const std::vector<float>& motion_std() const { return std_; }
  // Device bytes the weights took when they were uploaded (measured).
  std::uint64_t weights_bytes() const { return weights_bytes_; }

 private:
  Pipeline(cl::Context& ctx, const model_io::Model& model, std::size_t memory_before);
  // `clips`: the request's gestures normalised once (empty when nothing is injected);
  // `injections`: the request's tags placed once (jmi::place_tags), all utterances.
  Result run_batch(const Request& request, const std::vector<std::vector<float>>& clips,
                   const std::vector<jmi::Injection>& injections,
                   const std::vector<int>& utterances,
                   const std::function<void(int, int)>& progress) const;

  std::vector<float> mean_, std_;  // motion_mean / motion_std on the host, for JMI clips and output
  model::Denoiser denoiser_;
  std::uint64_t weights_bytes_ = 0;
};

}  // namespace sigcl::pipeline
