#pragma once
// Joint Motion Integration, the host's part: where each tagged gesture lands (word-midpoint
// centring, docs/sampling.md, paper §3.3). The crop per window and the profile τ are built by
// ops::JmiPlanBuilder (host/ops/jmi.h) from these placements.
#include <vector>


namespace sigcl::jmi {

// The paper's defaults (docs/design.md#jmi); every other default refers to these.
constexpr float kDefaultLambda = 0.65f;  // λ_inj
constexpr int kDefaultBlend = 10;        // B_blend, frames

struct TagRequest {
  int utterance = 0;
  int clip = 0;             // index into the request's clips
  int clip_frames = 0;      // N_m
  double word_start = 0;    // seconds (s_k); a tag given by time uses start = end = t
  double word_end = 0;      // seconds (e_k)
  float lambda = kDefaultLambda;
  int blend = kDefaultBlend;
  int id = 0;               // the caller's name for the tag (e.g. its index in the utterance)
};

struct Placement {
  TagRequest tag;
  int s_star = 0;  // first global frame of the clip (may be < 0)
  int e_star = 0;  // s* + N_m
  int begin = 0;   // [s*, e*) ∩ [0, L)
  int end = 0;
  bool empty() const { return end <= begin; }
};

// s* = floor(fps·(s+e)/2 + 0.5) − floor(N_m/2).
int clip_start(double word_start, double word_end, int clip_frames, int fps);

// Places every tag on its utterance; per utterance in order of s* (ties keep the given order).
std::vector<Placement> place_tags(const std::vector<TagRequest>& tags,
                                  const std::vector<int>& lengths, int fps);

}  // namespace sigcl::jmi
