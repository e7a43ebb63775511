#pragma once
// Joint Motion Integration, the host's part: the injection record of each tagged gesture and
// where it lands (word-midpoint centring, docs/sampling.md, paper §3.3). The crop per window
// and the profile τ are built by ops::JmiPlanBuilder (host/ops/jmi.h) from these records.
#include <vector>

namespace sigcl::jmi {

// The paper's defaults (docs/design.md#jmi); every other default refers to these.
constexpr float kDefaultLambda = 0.65f;  // λ_inj
constexpr int kDefaultBlend = 10;        // B_blend, frames

// One tagged gesture of a request: built once per request (place_tags, in Pipeline::run) and
// read as it is by the device plan (ops::JmiPlanBuilder crops it per window), the result and the
// JSON summary. λ_inj and B_blend are the request's (pipeline::Request), not a tag's.
struct Injection {
  int utterance = 0;      // index into the request's utterances
  int gesture = 0;        // index into the request's gestures: the clip and its active mask
  int clip_frames = 0;    // N_m
  double word_start = 0;  // seconds (s_k); a tag given by time uses start = end = t
  double word_end = 0;    // seconds (e_k)
  int tag = 0;            // the tag's index in its utterance
  // Its placement, filled by place_tags:
  int s_star = 0;  // first global frame of the clip (may be < 0)
  int e_star = 0;  // s* + N_m
  int begin = 0;   // [s*, e*) ∩ [0, L)
  int end = 0;
  bool empty() const { return end <= begin; }
};

// s* = floor(fps·(s+e)/2 + 0.5) − floor(N_m/2).
int clip_start(double word_start, double word_end, int clip_frames, int fps);

// Places every tag on its utterance (`lengths`: L per utterance); returns them utterance-major,
// per utterance in order of s* (ties keep the given order): the order JMI applies them.
std::vector<Injection> place_tags(std::vector<Injection> tags, const std::vector<int>& lengths,
                                  int fps);

}  // namespace sigcl::jmi
