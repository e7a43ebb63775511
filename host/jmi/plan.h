#pragma once
// Joint Motion Integration, the host's part: where each tagged gesture lands (word-midpoint
// centring), its temporal profile τ, and the per-window segments the device blend applies
// (docs/sampling.md, paper §3.3 and appendix "Per-Step JMI Intervention").
#include <vector>

#include "host/sampler/windows.h"

namespace sigcl::jmi {

struct TagRequest {
  int utterance = 0;
  int clip = 0;             // index into the request's clips
  int clip_frames = 0;      // N_m
  double word_start = 0;    // seconds (s_k); a tag given by time uses start = end = t
  double word_end = 0;      // seconds (e_k)
  float lambda = 0.65f;     // λ_inj
  int blend = 10;           // B_blend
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

// τ_i = clamp(min(i+1, N_m − i)/(B_blend + 1), 0, 1) over the whole clip.
std::vector<float> tau_profile(int clip_frames, int blend);

// Places every tag on its utterance; per utterance in order of s* (ties keep the given order).
std::vector<Placement> place_tags(const std::vector<TagRequest>& tags,
                                  const std::vector<int>& lengths, int fps);

// One placement's part inside one window.
struct Segment {
  int slot = 0;         // batch index of the window
  int local_begin = 0;  // frames [local_begin, local_end) of the window
  int local_end = 0;
  int clip_frame = 0;   // clip frame at local_begin (g − s*)
  int placement = 0;    // index into place_tags' result
};

// Every non-empty intersection of a placement with a window, grouped by slot (ascending) and,
// within a slot, in placement order — the order the blend must apply them.
std::vector<Segment> window_segments(const sampler::WindowPlan& plan,
                                     const std::vector<Placement>& placements);

}  // namespace sigcl::jmi
